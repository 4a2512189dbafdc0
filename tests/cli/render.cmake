# plateau render / study images: presets, scene files, and every kind of bad scene.
set(_scenes ${CMAKE_CURRENT_SOURCE_DIR}/scenes)

foreach(preset 120cell hypercube 5cell double-bubble evolver)
  plateau_cli_test(render_preset_${preset} EXIT 0 STDOUT "rendered ${preset}.*wrote EXR.*wrote PNG"
    EXISTS ${preset}.exr ${preset}.png
    ARGS render --preset ${preset} --size 64x36 --quiet)
endforeach()
plateau_cli_test(render_scene_file EXIT 0 STDOUT "wrote OCIO config" EXISTS out/tiny.exr out/tiny.png out/plateau.ocio
  ARGS render ${_scenes}/tiny.json --out out)
plateau_cli_test(render_set_override EXIT 0 STDOUT "scheme rgb2 \\(6 nodes\\)" EXISTS tiny.png
  ARGS render ${_scenes}/tiny.json --set render.scheme=rgb2 --set camera.width=32)
plateau_cli_test(render_list_presets EXIT 0 STDOUT "120cell\n5cell\ndouble-bubble\nevolver\nhypercube" ARGS render --list-presets)

foreach(bad
    "bad_json|bad_json.json:2:28: invalid JSON"
    "unknown_key|camera.fvo_deg: unknown key \\(did you mean 'fov_deg'\\?\\)"
    "wrong_type|camera.width: expected an integer, got string \"wide\""
    "fov_180|camera.fov_deg: 180 is out of range \\(0, 180\\)"
    "zero_width|camera.width: 0 is out of range"
    "huge|camera.width: 100000 is out of range"
    "negative_thickness|base_nm"
    "missing_mesh|no_such_mesh.off"
    "missing_env|no_such_map.exr"
    "bad_scheme|render.scheme: 'foo'"
    "bad_aov|unknown AOV 'thicknes_nm' \\(did you mean 'thickness_nm'\\?\\)")
  string(REPLACE "|" ";" parts "${bad}")
  list(GET parts 0 tag)
  list(GET parts 1 regex)
  plateau_cli_test(render_bad_${tag} EXIT 2 STDERR "${regex}" NOT_EXISTS scene.exr scene.png ${tag}.exr ${tag}.png
    ARGS render ${_scenes}/${tag}.json)
endforeach()
plateau_cli_test(render_missing_scene EXIT 2 STDERR "nope.json: cannot read the scene file \\(no such file\\)" ARGS render nope.json)
plateau_cli_test(render_unknown_preset EXIT 2 STDERR "--preset: 'cube': unknown preset" ARGS render --preset cube)
plateau_cli_test(render_bad_set EXIT 2 STDERR "--set: 'camera.width'" ARGS render --preset hypercube --set camera.width)
plateau_cli_test(render_set_out_of_range EXIT 2 STDERR "camera.fov_deg: 200 is out of range"
  NOT_EXISTS hypercube.png ARGS render --preset hypercube --set camera.fov_deg=200)

plateau_cli_test(study_images_small EXIT 0 STDOUT "uniform16 +16 .*rgb2 +6 "
  EXISTS images.csv images.json pareto.png heat/dE00_rgb2.png
  ARGS study images --preset hypercube --size 48x27 --repeats 1 --schemes uniform16,rgb2
       --csv images.csv --json images.json --png pareto.png --heatmaps heat)
plateau_cli_test(study_images_bad_scheme EXIT 2 STDERR "render.scheme: 'nope'" NOT_EXISTS images.csv
  ARGS study images --preset hypercube --schemes uniform16,nope --csv images.csv)
plateau_cli_test(study_images_shortcuts EXIT 0
  STDOUT "shortcuts, each switched off alone.*full +skip_misses .*uniform16 +single_polarisation +[0-9.]+ +[0-9.]+ +-?[0-9.]+ +-?[0-9.]+% +0 "
  EXISTS images.json
  ARGS study images --preset hypercube --size 48x27 --repeats 1 --schemes uniform16 --shortcuts all --json images.json)
plateau_cli_test(study_images_bad_shortcut EXIT 2
  STDERR "--shortcuts: 'recurence': unknown shortcut \\(did you mean 'recurrence'\\?\\); known: skip_misses"
  NOT_EXISTS images.json
  ARGS study images --preset hypercube --shortcuts skip_misses,recurence --json images.json)

# Sequences: names, resume (finished frames are skipped), bad options.
plateau_cli_test(render_frames EXIT 0 STDOUT "sequence hypercube: 3 frames \\(3 to render" EXISTS hypercube.0001.png hypercube.0003.png
  NOT_EXISTS hypercube.0004.png ARGS render --preset hypercube --size 40x24 --quiet --frames 3 --rotate4d-per-frame xw:1 --set output.exr=)
plateau_cli_test(render_frames_need_frames EXIT 2 STDERR "--rotate4d-per-frame and --drift need --frames N"
  ARGS render --preset hypercube --rotate4d-per-frame xw:1)
plateau_cli_test(render_frames_bad_plane EXIT 2 STDERR "--rotate4d-per-frame: 'xq': unknown plane"
  ARGS render --preset hypercube --frames 2 --rotate4d-per-frame xq:1)
