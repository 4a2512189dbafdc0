# plateau design nodes / curve / validate, and designed:NAME|FILE.json schemes everywhere a scheme goes.
set(_designed ${CMAKE_CURRENT_SOURCE_DIR}/designed)

# A small design (a few seconds), then the file used as a scheme by the study and the chart.
plateau_cli_test(design_nodes_writes_a_set EXIT 0
  STDOUT "design: 4 nodes.*start 1/2 wavenumber.*dE00 on the held-out grid.*wrote set.json"
  EXISTS set.json
  ARGS design nodes --nodes 4 --thickness 0:200 --angles 0:30 --angle-step 30 --thickness-step 10 --starts 2 --out set.json)
plateau_cli_test(design_shipped_set_in_study EXIT 0 STDOUT "designed:d1um +8.0 .*designed:d2um +12.0"
  ARGS study sampling --schemes designed:d1um,designed:d2um --thickness 0:1000:100 --angles 0,30 --repeats 1)
plateau_cli_test(design_shipped_set_in_chart EXIT 0 STDOUT "wrote CSV" EXISTS c.csv
  ARGS chart --schemes full,designed:d1um --thickness 0:600:20 --angles 0 --csv c.csv)
plateau_cli_test(design_set_file_in_study EXIT 0 STDOUT "designed:.*d1um.json"
  ARGS study sampling --schemes designed:${PROJECT_SOURCE_DIR}/data/designed/d1um.json --thickness 0:300:100
  --angles 0 --repeats 1)
plateau_cli_test(design_schemes_lists_shipped_sets EXIT 0 STDOUT "d1um +8 nodes.*d2um +12 nodes" ARGS schemes)
plateau_cli_test(design_validate_small EXIT 0 STDOUT "held-out grid.*angle 85 deg.*stack of 4 films, polarisation tracked.*holds at every angle up to"
  ARGS design validate designed:d1um --target 0.5)
plateau_cli_test(design_curve_small EXIT 0 STDOUT "0–200 nm \\| 2 \\|.*wrote JSON" EXISTS curve.json curve.csv
  ARGS design curve --ranges 200 --targets 2 --starts 1 --angle-step 30 --thickness-step 10 --json curve.json --csv curve.csv)
plateau_cli_test(design_render_auto EXIT 0 STDOUT "auto:2 chose .* nodes\\): max dE00 .* <= 2 .*probe met.*rendered"
  EXISTS tiny.png ARGS render ${CMAKE_CURRENT_SOURCE_DIR}/scenes/tiny.json --set render.scheme=auto:2 --set camera.width=32)

# Bad designed sets: one line naming the file and the key, exit status 2.
foreach(bad
    "missing_nodes|missing_nodes.json: nodes_nm: missing \\(required\\)"
    "missing_weights_z|missing_weights_z.json: weights.Z: missing \\(required\\)"
    "missing_observer|missing_observer.json: design.observer: missing \\(required\\)"
    "node_outside|node_outside.json: nodes_nm\\[0\\]: 360 nm is outside \\[380, 780\\] nm"
    "weight_overflow|weight_overflow.json: invalid JSON: .*number overflow"
    "weight_null|weight_null.json: weights.X\\[2\\]: expected a number, got null"
    "weights_not_white|weights_not_white.json: weights.X: the weights sum to .*not to the white")
  string(REPLACE "|" ";" parts "${bad}")
  list(GET parts 0 tag)
  list(GET parts 1 regex)
  plateau_cli_test(design_bad_${tag} EXIT 2 STDERR "${regex}" NOT_EXISTS s.json
    ARGS study sampling --schemes designed:${_designed}/${tag}.json --thickness 0:100:50 --angles 0 --json s.json)
endforeach()
plateau_cli_test(design_unknown_set EXIT 2 STDERR "--schemes: 'designed:d3um': no shipped designed set 'd3um' \\(shipped: d1um, d2um"
  ARGS study sampling --schemes designed:d3um)
plateau_cli_test(design_bad_nodes EXIT 2 STDERR "--nodes: '2'" NOT_EXISTS x.json ARGS design nodes --nodes 2 --out x.json)
plateau_cli_test(design_bad_thickness EXIT 2 STDERR "--thickness: '5:1'" NOT_EXISTS x.json
  ARGS design nodes --thickness 5:1 --out x.json)
plateau_cli_test(design_bad_angles EXIT 2 STDERR "--angles: '0:95'" NOT_EXISTS x.json ARGS design nodes --angles 0:95 --out x.json)
plateau_cli_test(design_needs_out EXIT 2 STDERR "--out is required" ARGS design nodes --nodes 5)
plateau_cli_test(design_render_bad_auto EXIT 2 STDERR "render.scheme: 'auto:0': TOL must be in"
  ARGS render ${CMAKE_CURRENT_SOURCE_DIR}/scenes/tiny.json --set render.scheme=auto:0)
