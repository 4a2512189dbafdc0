# plateau render / study images: presets, scene files, and every kind of bad scene.
set(_scenes ${CMAKE_CURRENT_SOURCE_DIR}/scenes)

foreach(preset 120cell hypercube 5cell double-bubble evolver evolver-cluster evolver-frame draining-bubble
    draining-double-bubble)
  plateau_cli_test(render_preset_${preset} EXIT 0 STDOUT "rendered ${preset}.*wrote EXR.*wrote PNG"
    EXISTS ${preset}.exr ${preset}.png
    ARGS render --preset ${preset} --size 64x36 --quiet)
endforeach()
plateau_cli_test(render_scene_file EXIT 0 STDOUT "wrote OCIO config" EXISTS out/tiny.exr out/tiny.png out/plateau.ocio
  ARGS render ${_scenes}/tiny.json --out out)
plateau_cli_test(render_set_override EXIT 0 STDOUT "scheme rgb2 \\(6 nodes\\)" EXISTS tiny.png
  ARGS render ${_scenes}/tiny.json --set render.scheme=rgb2 --set camera.width=32)
plateau_cli_test(render_list_presets EXIT 0
  STDOUT "120cell\n5cell\ndouble-bubble\ndraining-bubble\ndraining-double-bubble\nevolver\nevolver-cluster\nevolver-frame\nhypercube"
  ARGS render --list-presets)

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
# EXR storage: a compression with its level and the channel precision; a bad level is refused.
plateau_cli_test(render_exr_storage EXIT 0 STDOUT "wrote EXR" EXISTS tiny.exr
  ARGS render ${_scenes}/tiny.json --set output.compression=piz --set output.precision=float --set output.png_level=9 --out .)
plateau_cli_test(render_bad_compression_level EXIT 2 STDERR "output.compression: 'zip:12': zlib level"
  NOT_EXISTS tiny.exr tiny.png ARGS render ${_scenes}/tiny.json --set output.compression=zip:12 --out .)
plateau_cli_test(render_bad_precision EXIT 2 STDERR "output.precision: 'double'" NOT_EXISTS tiny.exr tiny.png
  ARGS render ${_scenes}/tiny.json --set output.precision=double --out .)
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
# The documented scene where early termination triggers (docs/render.md): 24 films at grazing
# incidence, so rays are stopped (the last column, non-zero).
plateau_cli_test(study_images_grazing_stack_terminates EXIT 0
  STDOUT "uniform16 +early_termination +[^\n]* [1-9][0-9]*\n"
  ARGS study images --scene ${PROJECT_SOURCE_DIR}/data/stack/grazing-stack.json --size 32x18 --repeats 1
       --schemes uniform16 --shortcuts early_termination)
plateau_cli_test(study_images_bad_shortcut EXIT 2
  STDERR "--shortcuts: 'recurence': unknown shortcut \\(did you mean 'recurrence'\\?\\); known: skip_misses"
  NOT_EXISTS images.json
  ARGS study images --preset hypercube --shortcuts skip_misses,recurence --json images.json)

# Sequences: names, resume (finished frames are skipped), bad options.
plateau_cli_test(render_frames EXIT 0 STDOUT "sequence hypercube: 3 frames \\(3 to render" EXISTS hypercube.0001.png hypercube.0003.png
  NOT_EXISTS hypercube.0004.png ARGS render --preset hypercube --size 40x24 --quiet --frames 3 --rotate4d-per-frame xw:1 --set output.exr=)
plateau_cli_test(render_frames_need_frames EXIT 2 STDERR "--rotate4d-per-frame, --drift and --drain-seconds need --frames N"
  ARGS render --preset hypercube --rotate4d-per-frame xw:1)
plateau_cli_test(render_frames_bad_plane EXIT 2 STDERR "--rotate4d-per-frame: 'xq': unknown plane"
  ARGS render --preset hypercube --frames 2 --rotate4d-per-frame xq:1)

# Draining films (film.thickness.model = drainage): a sequence over drainage time, each frame at
# its own time; the options it needs and forbids; a time step the step rule forbids.
plateau_cli_test(render_drain_frames EXIT 0
  STDOUT "drainage from t = 60 s to 660 s.*frame +2/3: t = 360 s.*frame +3/3: t = 660 s"
  EXISTS draining-bubble.0001.png draining-bubble.0003.png NOT_EXISTS draining-bubble.0004.png
  ARGS render --preset draining-bubble --size 40x30 --quiet --frames 3 --drain-seconds 600 --set output.exr=
       --set film.thickness.mesh_resolution=12)
plateau_cli_test(render_drain_single EXIT 0 STDOUT "drainage: t = 300 s, [0-9]+ steps, thickness .* nm, liquid"
  EXISTS d.png ARGS render --preset draining-bubble --size 40x30 --quiet --set film.thickness.time_s=300
       --set film.thickness.mesh_resolution=12 --set output.exr= --set output.png=d.png)
plateau_cli_test(render_drain_needs_frames EXIT 2 STDERR "--drain-seconds need --frames N"
  ARGS render --preset draining-bubble --drain-seconds 60)
plateau_cli_test(render_drain_needs_drainage EXIT 2 STDERR "--drain-seconds: the scene's thickness model is noise"
  NOT_EXISTS hypercube.0001.png ARGS render --preset hypercube --frames 2 --drain-seconds 60)
plateau_cli_test(render_drain_negative EXIT 2 STDERR "--drain-seconds: '-5': must be in \\[0, 1e10\\] seconds"
  ARGS render --preset draining-bubble --frames 2 --drain-seconds -5)
plateau_cli_test(render_drain_no_drift EXIT 2 STDERR "--drift moves the noise pattern"
  ARGS render --preset draining-bubble --frames 2 --drift 0.01)
plateau_cli_test(render_drain_bad_model EXIT 2 STDERR "film.thickness: model=drain: expected noise or drainage"
  NOT_EXISTS hypercube.png ARGS render --preset hypercube --set film.thickness.model=drain)
plateau_cli_test(render_drain_forbidden_step EXIT 2
  STDERR "film.thickness: step_s=100: a step of 60 s exceeds the step rule's limit of [0-9.e-]+ s on film 0 at t = 0 s"
  NOT_EXISTS draining-bubble.png draining-bubble.exr
  ARGS render --preset draining-bubble --size 40x30 --quiet --set film.thickness.step_s=100
       --set film.thickness.mesh_resolution=12)
plateau_cli_test(render_drain_negative_time EXIT 2 STDERR "time_s"
  NOT_EXISTS draining-bubble.png ARGS render --preset draining-bubble --size 40x30 --set film.thickness.time_s=-1)

# The memory a render is checked against before it starts (render_memory_bytes) against what
# it used (the peak resident memory beyond that before rendering, which `plateau render`
# prints), for each of the estimate's phases: rendering with pooled refinement and AOVs; two
# eyes joined side by side (both eyes and one joined plane at a time); the widest joined plane
# (spectral channels); a first pass of several samples (its sums kept per pixel); colour
# copies for an ACEScg EXR beside the PNG. Not under sanitizers, whose shadow memory and
# quarantine change what is resident.
if(NOT PLATEAU_SANITIZE)
  set(_memory_cases
    "mono_aovs_pooled|--preset@@120cell@@--size@@1920x1080"
    "stereo_side_by_side|--preset@@120cell@@--size@@1920x1080@@--set@@render.stereo=side-by-side"
    "stereo_spectral|--preset@@hypercube@@--size@@1280x720@@--set@@render.stereo=side-by-side@@--set@@output.spectral=true"
    "two_samples_first|--preset@@hypercube@@--size@@1280x720@@--set@@render.samples_per_pixel=2"
    "acescg_and_png|--preset@@hypercube@@--size@@1280x720@@--set@@output.colorspace=ACEScg")
  foreach(_case IN LISTS _memory_cases)
    string(FIND "${_case}" "|" _bar)
    string(SUBSTRING "${_case}" 0 ${_bar} _name)
    math(EXPR _bar "${_bar} + 1")
    string(SUBSTRING "${_case}" ${_bar} -1 _args)
    add_test(NAME cli.render_memory_estimate_holds_${_name}
      COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:plateau>@@render@@--quiet@@${_args}"
        -DWORKDIR=${PLATEAU_CLI_WORK}/render_memory_${_name} -DMAX_RATIO=1.5
        -P ${CMAKE_CURRENT_SOURCE_DIR}/memory_check.cmake)
    set_tests_properties(cli.render_memory_estimate_holds_${_name} PROPERTIES LABELS "cli")
  endforeach()
endif()
