# The display of renders: the OCIO config written beside an image reproduces its PNG from its EXR
# (oiiotool, within 1/255), for both views, with an exposure and with gamut compression; the
# exposure rule (a fixed 0 for presets and scene files, "auto" only when asked, one exposure for
# every frame of a sequence); stereo pairs.
find_program(PLATEAU_OIIOTOOL oiiotool)
find_program(PLATEAU_IDIFF idiff)
find_program(PLATEAU_IINFO iinfo)
set(_scenes ${CMAKE_CURRENT_SOURCE_DIR}/scenes)

function(plateau_display_test name check)
  cmake_parse_arguments(T "" "NAME;VIEW;EXPECT" "ARGS" ${ARGN})
  list(JOIN T_ARGS "@@" args)
  set(defs -DPLATEAU=$<TARGET_FILE:plateau> -DOIIOTOOL=${PLATEAU_OIIOTOOL} -DIDIFF=${PLATEAU_IDIFF}
    -DIINFO=${PLATEAU_IINFO} -DWORKDIR=${PLATEAU_CLI_WORK}/${name} -DCHECK=${check} -DARGS=${args})
  if(T_NAME)
    list(APPEND defs -DNAME=${T_NAME})
  endif()
  if(T_VIEW)
    list(APPEND defs "-DVIEW=${T_VIEW}")
  endif()
  if(DEFINED T_EXPECT)
    list(APPEND defs "-DEXPECT=${T_EXPECT}")
  endif()
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/display_check.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
endfunction()

if(PLATEAU_OIIOTOOL AND PLATEAU_IDIFF AND PLATEAU_IINFO)
  plateau_display_test(ocio_roundtrip_aces roundtrip NAME hypercube VIEW "ACES 1.0 - SDR Video"
    ARGS --preset hypercube --size 160x90 --quiet --set output.ocio=hypercube.ocio)
  plateau_display_test(ocio_roundtrip_standard_exposure roundtrip NAME hypercube VIEW "Standard"
    ARGS --preset hypercube --size 160x90 --quiet --set output.ocio=hypercube.ocio --set output.view=standard
         --set output.exposure=1.5)
  plateau_display_test(ocio_roundtrip_auto_exposure roundtrip NAME 120cell VIEW "ACES 1.0 - SDR Video"
    ARGS --preset 120cell --size 160x90 --quiet --set output.ocio=120cell.ocio --set output.exposure=\"auto\")
  # The exposure rule.
  plateau_display_test(exposure_rule_scene_file exposure EXPECT "+0.000" ARGS ${_scenes}/tiny.json)
  plateau_display_test(exposure_rule_preset exposure EXPECT "+0.000" ARGS --preset 5cell --size 48x27 --quiet)
  plateau_display_test(exposure_rule_sequence_auto exposure
    ARGS --preset hypercube --size 48x27 --quiet --frames 3 --rotate4d-per-frame xw:20 --set output.exr=
         --set output.exposure=\"auto\")
endif()
plateau_cli_test(exposure_auto_sequence_meters_once EXIT 0 STDOUT "auto exposure metered on frame 1: [-+][0-9.]+ stops, used for every frame"
  ARGS render --preset hypercube --size 48x27 --quiet --frames 2 --rotate4d-per-frame xw:20 --set output.exr= --set output.exposure="auto")
plateau_cli_test(render_bad_view EXIT 2 STDERR "output.view: 'filmic'" NOT_EXISTS hypercube.png
  ARGS render --preset hypercube --size 48x27 --set output.view=filmic)
plateau_cli_test(render_bad_light_spectrum EXIT 2 STDERR "environment.light_spectrum: 'sodium': unknown illuminant" NOT_EXISTS hypercube.png
  ARGS render --preset hypercube --size 48x27 --set environment.light_spectrum=sodium)
plateau_cli_test(render_light_spectra EXIT 0 STDOUT "wrote PNG" EXISTS hypercube.png
  ARGS render --preset hypercube --size 48x27 --quiet --set environment.light_spectrum=blackbody:3000 --set environment.window_spectrum=A)

# Stereo pairs.
plateau_cli_test(render_stereo_side_by_side EXIT 0 STDOUT "96x27.*stereo side-by-side: eye separation 0.1, convergence distance 4"
  EXISTS hypercube.png ARGS render --preset hypercube --size 48x27 --quiet --set render.stereo=side-by-side
  --set render.eye_separation=0.1 --set render.convergence_distance=4)
plateau_cli_test(render_stereo_anaglyph EXIT 0 STDOUT "48x27.*stereo anaglyph" EXISTS hypercube.png hypercube.exr
  ARGS render --preset hypercube --size 48x27 --quiet --set render.stereo=anaglyph)
plateau_cli_test(render_stereo_bad_mode EXIT 2 STDERR "render.stereo: 'over-under'" NOT_EXISTS hypercube.png
  ARGS render --preset hypercube --size 48x27 --set render.stereo=over-under)
plateau_cli_test(render_stereo_anaglyph_spectral EXIT 2 STDERR "an anaglyph has no spectral channels" NOT_EXISTS hypercube.png
  ARGS render --preset hypercube --size 48x27 --set render.stereo=anaglyph --set output.spectral=true)

# Anti-aliasing keys and the study that measures them.
plateau_cli_test(render_bad_filter EXIT 2 STDERR "render.filter: 'sinc': unknown filter" NOT_EXISTS hypercube.png
  ARGS render --preset hypercube --size 48x27 --set render.filter=sinc)
plateau_cli_test(render_spp_and_old_name EXIT 2 STDERR "render.samples_per_pixel: give render.spp or its older name" NOT_EXISTS hypercube.png
  ARGS render --preset hypercube --size 48x27 --set render.spp=2 --set render.samples_per_pixel=2)
plateau_cli_test(render_anti_aliasing_reported EXIT 0 STDOUT "anti-aliasing: blackman-harris:1.5 filter, 1 spp, the centre, refined to 8 in [0-9]+ pixels"
  EXISTS hypercube.png ARGS render --preset hypercube --size 48x27 --quiet)
plateau_cli_test(study_aa_table EXIT 0 STDOUT "  4\\+16 +[0-9.]+ +[0-9.]+% +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+"
  ARGS study aa --preset hypercube --size 64x36 --configs 1,4+16 --reference-spp 32 --tile-fraction 2)
plateau_cli_test(study_aa_stepped EXIT 0 STDOUT "  1\\+4\\+16 +[0-9.]+ +[0-9.]+% +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+"
  ARGS study aa --preset hypercube --size 64x36 --configs 1+4+16 --reference-spp 32 --tile-fraction 2)
plateau_cli_test(study_aa_bad_step EXIT 2 STDERR "--configs: '1\\+16\\+8': the step must lie between the first pass and the total"
  ARGS study aa --preset hypercube --size 64x36 --configs 1+16+8)
plateau_cli_test(render_anti_aliasing_steps_reported EXIT 0 STDOUT "the centre, refined to 4 in [0-9]+ pixels \\([0-9.]+%\\), 8 in [0-9]+"
  EXISTS hypercube.png ARGS render --preset hypercube --size 48x27 --quiet --set render.adaptive_step=4)
plateau_cli_test(render_bad_adaptive_step EXIT 2 STDERR "render.adaptive_step.*16: must lie between render.spp \\(1\\) and render.adaptive_spp \\(8\\), or be 0" NOT_EXISTS hypercube.png
  ARGS render --preset hypercube --size 48x27 --set render.adaptive_step=16)
plateau_cli_test(render_bad_adaptive_test EXIT 2 STDERR "render.adaptive_test.*variance" NOT_EXISTS hypercube.png
  ARGS render --preset hypercube --size 48x27 --set render.adaptive_test=variance)
plateau_cli_test(study_aa_contrast_test EXIT 0 STDOUT "contrast test at 12"
  ARGS study aa --preset hypercube --size 64x36 --configs 1+16 --reference-spp 32 --tile-fraction 2 --set render.adaptive_test=contrast)
plateau_cli_test(study_aa_bad_config EXIT 2 STDERR "--configs: '8\\+4': the adaptive total must exceed the first pass"
  ARGS study aa --preset hypercube --size 64x36 --configs 8+4)
