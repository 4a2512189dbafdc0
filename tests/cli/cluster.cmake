# CLI checks of `plateau cluster` and `plateau thickness`: counts, angles, exports,
# and bad input (exit status 2 with a message naming the file and line).

set(_plateau $<TARGET_FILE:plateau>)
set(_evolver ${PLATEAU_DATA_DIR}/evolver/double_bubble_equal.off)
set(_out ${CMAKE_CURRENT_BINARY_DIR}/cluster_out)
file(MAKE_DIRECTORY ${_out})

function(plateau_cluster_cli name regex)
  add_test(NAME ${name} COMMAND ${_plateau} ${ARGN})
  set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}" LABELS cli)
endfunction()

# Expects exit status 2 and an error matching `regex`.
function(plateau_cluster_cli_error name regex)
  string(REPLACE ";" "|" _args "${ARGN}")
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DPLATEAU=${_plateau} "-DARGS=${_args}" -DRC=2 "-DREGEX=${regex}"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/cluster_expect.cmake)
  set_tests_properties(${name} PROPERTIES LABELS cli)
endfunction()

# --- counts, layers, angles -------------------------------------------------------------------
plateau_cluster_cli(cli.cluster_info_120cell
  "\"region_count\": 120,.*\"bounded_region_count\": 119,.*\"film_count\": 720,.*\"border_count\": 1200,.*\"vertex_count\": 600,.*\"layers\": \\[[ \n]*1,[ \n]*12,[ \n]*20,[ \n]*12,[ \n]*30,[ \n]*12,[ \n]*20,[ \n]*12,[ \n]*1[ \n]*\\]"
  cluster info 120cell --json)
# Every border angle is 120° to better than 1e-9° (the text prints max |angle - 120|).
plateau_cluster_cli(cli.cluster_info_120cell_angles "max \\|angle - 120\\| = [0-9.]+e-(09|1[0-9]|[2-9][0-9]) deg"
  cluster info 120cell)
plateau_cluster_cli(cli.cluster_info_120cell_swirled "max \\|angle - 120\\| = [0-9.]+e-(09|1[0-9]|[2-9][0-9]) deg"
  cluster info 120cell --rotate4d 10,0,30,0,-20,15 --pole 7)
plateau_cluster_cli(cli.cluster_info_hypercube
  "\"region_count\": 8,.*\"bounded_region_count\": 7,.*\"film_count\": 24,.*\"border_count\": 32,.*\"vertex_count\": 16,"
  cluster info hypercube --json)
plateau_cluster_cli(cli.cluster_info_5cell
  "\"region_count\": 5,.*\"bounded_region_count\": 4,.*\"film_count\": 10,.*\"border_count\": 10,.*\"vertex_count\": 5,"
  cluster info 5cell --json)
plateau_cluster_cli(cli.cluster_info_double_bubble "regions        3 \\(2 bounded.*films          3.*borders        1 "
  cluster info double-bubble:0.5)
# The Evolver double bubble: two bodies of volume 1 (meta.txt), 96 angles 118.12..123.75°.
plateau_cluster_cli(cli.cluster_info_evolver
  "regions        3 \\(2 bounded.*border angles  96 sectors: min 118\\.12.*max 123\\.75.*\n +1 +1 +- +1\n +2 +1 +- +1\n"
  cluster info ${_evolver})

# --- exports ----------------------------------------------------------------------------------
plateau_cluster_cli(cli.cluster_export_120cell
  "wrote [^\n]*cluster_120cell\\.vtp: 129600 triangles, 720 films.*triangle centroids within"
  cluster export 120cell --vtp ${_out}/cluster_120cell.vtp)
plateau_cluster_cli(cli.cluster_export_evolver_roundtrip "wrote [^\n]*evolver_copy\\.off and [^\n]*evolver_copy\\.bodies\\.csv: 2816 triangles, 3 films, 1395 shared vertices"
  cluster export ${_evolver} --off ${_out}/evolver_copy.off --ply ${_out}/evolver_copy.ply --obj ${_out}/evolver_copy.obj)
plateau_cluster_cli(cli.cluster_info_evolver_copy "border angles  96 sectors: min 118\\.12"
  cluster info ${_out}/evolver_copy.off)
set_tests_properties(cli.cluster_info_evolver_copy PROPERTIES DEPENDS cli.cluster_export_evolver_roundtrip)
plateau_cluster_cli(cli.thickness_map "wrote [^\n]*thickness_db\\.exr: 64x48, double-bubble"
  thickness --cluster double-bubble --exr ${_out}/thickness_db.exr --size 64x48 --thickness-field base_nm=400,amplitude_nm=150)

# --- bad input: exit 2, the file and line named -----------------------------------------------
set(_bad ${CMAKE_CURRENT_BINARY_DIR}/cluster_bad)
file(MAKE_DIRECTORY ${_bad})
set(_tetra_csv "facet_index,frontbody,backbody\n0,1,0\n1,1,0\n2,1,0\n3,1,0\n")
file(WRITE ${_bad}/nan.off "OFF\n4 4 0\n0 0 0\n1 0 0\n0 nan 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
file(WRITE ${_bad}/nan.bodies.csv "${_tetra_csv}")
file(WRITE ${_bad}/short.off "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
file(WRITE ${_bad}/short.bodies.csv "facet_index,frontbody,backbody\n0,1,0\n1,1,0\n2,1,0\n")
file(WRITE ${_bad}/range.off "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 9\n3 0 3 2\n3 1 2 3\n")
file(WRITE ${_bad}/range.bodies.csv "${_tetra_csv}")
file(WRITE ${_bad}/four.off "OFF\n6 4 0\n0 0 0\n0 0 1\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0\n3 0 1 2\n3 0 1 3\n3 0 1 4\n3 0 1 5\n")
file(WRITE ${_bad}/four.bodies.csv "facet_index,frontbody,backbody\n0,1,0\n1,2,0\n2,3,0\n3,4,0\n")

plateau_cluster_cli_error(cli.cluster_error_missing_file "missing\\.off: cannot open OFF mesh: no such file"
  cluster info ${_bad}/missing.off)
plateau_cluster_cli_error(cli.cluster_error_nan "nan\\.off:5: vertex 2 coordinate: 'nan' is not a finite number"
  cluster info ${_bad}/nan.off)
plateau_cluster_cli_error(cli.cluster_error_bodies_length "short\\.bodies\\.csv:4: has 3 facet rows but [^\n]*short\\.off has 4 facets"
  cluster info ${_bad}/short.off)
plateau_cluster_cli_error(cli.cluster_error_index_range "range\\.off:8: face 1: vertex index 9 out of range \\[0, 3\\]"
  cluster info ${_bad}/range.off)
plateau_cluster_cli_error(cli.cluster_error_four_films "four\\.off:9: edge between vertices 0 and 1 is shared by 4 facets"
  cluster export ${_bad}/four.off --vtp ${_out}/never.vtp)
plateau_cluster_cli_error(cli.cluster_error_unknown_name "unknown cluster '120cel'" cluster info 120cel)
plateau_cluster_cli_error(cli.cluster_error_rotate4d "--rotate4d: '1,2,3': expected six angles" cluster info 120cell --rotate4d 1,2,3)
plateau_cluster_cli_error(cli.thickness_error_unknown_key "--thickness-field: unknown key 'bse_nm'"
  thickness --cluster bubble --exr ${_out}/never.exr --thickness-field bse_nm=400)
plateau_cluster_cli_error(cli.cluster_error_no_output "nothing to write" cluster export 5cell)

# Drainage: one map per time (NAME.t<T>s.exr), and --time-s only for the drainage model.
plateau_cli_test(thickness_drain_times EXIT 0
  STDOUT "drainage on bubble: immobile interfaces.*t = 0 s, 0 steps.*wrote m.t0s.exr.*t = 600 s, [0-9]+ steps.*wrote m.t600s.exr"
  EXISTS m.t0s.exr m.t600s.exr NOT_EXISTS m.exr
  ARGS thickness --cluster bubble --exr m.exr --size 32x24 --time-s 0,600
       --thickness-field model=drainage,initial_nm=2000,mesh_resolution=12)
plateau_cli_test(thickness_drain_noise_time EXIT 2 STDERR "--time-s: the noise field does not evolve" NOT_EXISTS m.exr
  ARGS thickness --cluster bubble --exr m.exr --time-s 60)
plateau_cli_test(thickness_drain_twice EXIT 2 STDERR "--time-s: '60' given twice" NOT_EXISTS m.t60s.exr
  ARGS thickness --cluster bubble --exr m.exr --time-s 60,60 --thickness-field model=drainage)
plateau_cli_test(thickness_drain_bad_floor EXIT 2 STDERR "--thickness-field: floor_nm" NOT_EXISTS m.exr
  ARGS thickness --cluster bubble --exr m.exr --thickness-field model=drainage,floor_nm=-3)
