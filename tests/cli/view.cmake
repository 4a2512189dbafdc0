# plateau view: offscreen screenshots (under Plateau's private Xvfb, and under xvfb-run), the
# screenshot and VTP checks of view_check, the scripted keys, and every kind of bad input.
#
# view_check reads what `plateau view` wrote: the screenshot must have the window's size and
# content in each of the four 3D views, both charts and the status bar; the VTP must hold every
# array with one value per point and dE00 >= 0. The view_check_fails_* tests show that the checks
# fail on a screenshot with an empty panel, and on a VTP without the arrays asked for.

add_executable(view_check ${CMAKE_CURRENT_SOURCE_DIR}/view_check.cpp)
target_include_directories(view_check PRIVATE ${PROJECT_SOURCE_DIR}/viz)
target_link_libraries(view_check PRIVATE plateau::core plateau_compile_options VTK::IOXML VTK::CommonDataModel)

set(_evolver ${PLATEAU_DATA_DIR}/evolver/double_bubble_equal.off)

# A check that runs after the plateau_cli_test `producer` (which sets up fixture `producer`).
function(plateau_view_check name producer)
  add_test(NAME cli.${name} COMMAND view_check ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED ${producer} LABELS "cli;view"
                       WORKING_DIRECTORY ${PLATEAU_CLI_WORK}/${producer})
endfunction()
function(plateau_view_producer name)
  set_tests_properties(cli.${name} PROPERTIES FIXTURES_SETUP ${name} LABELS "cli;view")
endfunction()

# --- screenshots: the three clusters of the README, small, checked panel by panel
plateau_cli_test(view_screenshot_120cell EXIT 0
  STDOUT "view 120cell: 119 bubbles, 720 films: 76320 vertices.*rgb2 +6 nodes: dE00 per vertex mean.*wrote v.png \\(900x520"
  EXISTS v.png ARGS view 120cell --screenshot v.png --size 900x520 --schemes uniform16)
plateau_view_producer(view_screenshot_120cell)
plateau_view_check(view_check_120cell view_screenshot_120cell screenshot v.png 900x520)

plateau_cli_test(view_screenshot_hypercube_preset EXIT 0 STDOUT "view hypercube: 7 bubbles, 24 films.*wrote v.png"
  EXISTS v.png ARGS view --preset hypercube --screenshot v.png --size 900x520 --resolution 16)
plateau_view_producer(view_screenshot_hypercube_preset)
plateau_view_check(view_check_hypercube view_screenshot_hypercube_preset screenshot v.png 900x520)

plateau_cli_test(view_screenshot_evolver EXIT 0 STDOUT "double_bubble_equal.off: 2 bubbles, 3 films.*wrote v.png"
  EXISTS v.png ARGS view ${_evolver} --screenshot v.png --size 900x520 --resolution 3 --schemes gauss8)
plateau_view_producer(view_screenshot_evolver)
plateau_view_check(view_check_evolver view_screenshot_evolver screenshot v.png 900x520)

# Every key, scripted: schemes, transparency, normal incidence, 4D rotation, dE00 range, camera.
plateau_cli_test(view_keys EXIT 0 STDOUT "wrote v.png"
  EXISTS v.png ARGS view 5cell --screenshot v.png --size 800x480 --resolution 12 --schemes uniform16,gauss8
  --keys n,p,n,t,i,i,bracketright,bracketright,bracketleft,d,Left,Up,Right,Down,r,h,h --quiet)
plateau_view_producer(view_keys)
plateau_view_check(view_check_keys view_keys screenshot v.png 800x480)

# The checks can fail: an empty 3D view, an empty chart panel, a blank image, a wrong size.
foreach(panel thickness reference dE00 charts all)
  add_test(NAME cli.view_check_fails_erased_${panel}
    COMMAND sh -c
      "$<TARGET_FILE:view_check> erase v.png ${panel} erased_${panel}.png && $<TARGET_FILE:view_check> screenshot erased_${panel}.png")
  set_tests_properties(cli.view_check_fails_erased_${panel} PROPERTIES WILL_FAIL TRUE
    FIXTURES_REQUIRED view_screenshot_120cell LABELS "cli;view" WORKING_DIRECTORY ${PLATEAU_CLI_WORK}/view_screenshot_120cell)
endforeach()
plateau_view_check(view_check_fails_size view_screenshot_120cell screenshot v.png 1200x700)
set_tests_properties(cli.view_check_fails_size PROPERTIES WILL_FAIL TRUE)

# Under xvfb-run, as CI runs a display-less job (DISPLAY comes from xvfb-run).
find_program(PLATEAU_XVFB_RUN xvfb-run)
if(PLATEAU_XVFB_RUN)
  add_test(NAME cli.view_under_xvfb_run COMMAND ${CMAKE_COMMAND}
    -DCMD=${PLATEAU_XVFB_RUN}@@-a@@$<TARGET_FILE:plateau>@@view@@hypercube@@--screenshot@@v.png@@--size@@800x480@@--resolution@@12
    -DEXPECT_EXIT=0 -DSTDOUT_REGEX=wrote\ v.png -DWORKDIR=${PLATEAU_CLI_WORK}/view_under_xvfb_run
    -DMUST_EXIST=${PLATEAU_CLI_WORK}/view_under_xvfb_run/v.png -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  set_tests_properties(cli.view_under_xvfb_run PROPERTIES FIXTURES_SETUP view_under_xvfb_run LABELS "cli;view")
  plateau_view_check(view_check_xvfb_run view_under_xvfb_run screenshot v.png 800x480)
endif()

# --- the VTP export: every array, the right sizes, dE00 >= 0
plateau_cli_test(view_export EXIT 0
  STDOUT "wrote v.vtp \\([0-9]+ points: thickness_nm, cos_incidence, colour_full, XYZ_full, colour_rgb2, XYZ_rgb2, dE00_rgb2, colour_uniform16"
  EXISTS v.vtp NOT_EXISTS v.png ARGS view hypercube --export v.vtp --resolution 8 --schemes uniform16,rgb1:650,550,470)
plateau_view_producer(view_export)
plateau_view_check(view_check_export view_export vtp v.vtp rgb2 uniform16 rgb1:650,550,470)
plateau_view_check(view_check_fails_export_scheme view_export vtp v.vtp gauss8)
set_tests_properties(cli.view_check_fails_export_scheme PROPERTIES WILL_FAIL TRUE)
plateau_cli_test(view_export_and_screenshot EXIT 0 STDOUT "wrote v.vtp.*wrote v.png" EXISTS v.vtp v.png
  ARGS view double-bubble --export v.vtp --screenshot v.png --size 640x400 --resolution 12 --normal-incidence)

# --- bad input: one clear line, exit 2, nothing written
plateau_cli_test(view_unknown_cluster EXIT 2 STDERR "unknown cluster 'dodecahedron': expected 5cell, 8cell"
  NOT_EXISTS v.png ARGS view dodecahedron --screenshot v.png)
plateau_cli_test(view_missing_file EXIT 2 STDERR "nope.off" NOT_EXISTS v.png ARGS view nope.off --screenshot v.png)
plateau_cli_test(view_unknown_preset EXIT 2 STDERR "--preset: 'cube': unknown preset" ARGS view --preset cube --screenshot v.png)
plateau_cli_test(view_no_cluster EXIT 2 STDERR "give a cluster .* or --preset NAME" ARGS view --screenshot v.png)
plateau_cli_test(view_bad_size EXIT 2 STDERR "--size: '10x10'" NOT_EXISTS v.png ARGS view 120cell --screenshot v.png --size 10x10)
plateau_cli_test(view_bad_size_text EXIT 2 STDERR "--size: 'big': expected WIDTHxHEIGHT" ARGS view 120cell --screenshot v.png --size big)
plateau_cli_test(view_bad_scheme EXIT 2 STDERR "--scheme.*'rgb9x'" NOT_EXISTS v.png ARGS view 120cell --scheme rgb9x --screenshot v.png)
plateau_cli_test(view_bad_camera EXIT 2 STDERR "--camera: '1,2': expected AZ,EL,DIST" ARGS view 120cell --camera 1,2 --screenshot v.png)
plateau_cli_test(view_bad_key EXIT 2 STDERR "--keys: 'x': unknown key" NOT_EXISTS v.png ARGS view 5cell --keys n,x --screenshot v.png)
plateau_cli_test(view_bad_field EXIT 2 STDERR "--thickness-field" ARGS view 5cell --thickness-field base_nm=-5 --screenshot v.png)
plateau_cli_test(view_bad_rotate4d_plane EXIT 2 STDERR "--rotate4d: 'xq:30': unknown plane 'xq'"
  ARGS view 120cell --rotate4d xq:30 --screenshot v.png)
plateau_cli_test(view_rotate4d_on_bubble EXIT 2 STDERR "rotate4d options apply only to 5cell, 8cell and 120cell"
  ARGS view bubble --rotate4d xw:30 --screenshot v.png)
plateau_cli_test(view_missing_directory EXIT 2 STDERR "no_such_dir" ARGS view 5cell --screenshot no_such_dir/v.png)
plateau_cli_test(view_bad_resolution EXIT 2 STDERR "--resolution: '0'" ARGS view 5cell --resolution 0 --screenshot v.png)
add_test(NAME cli.view_no_display COMMAND ${CMAKE_COMMAND}
  -DCMD=${CMAKE_COMMAND}@@-E@@env@@--unset=DISPLAY@@$<TARGET_FILE:plateau>@@view@@120cell
  -DEXPECT_EXIT=2 "-DSTDERR_REGEX=no display: DISPLAY is unset.*--screenshot"
  -DWORKDIR=${PLATEAU_CLI_WORK}/view_no_display -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
set_tests_properties(cli.view_no_display PROPERTIES LABELS "cli;view")

# Draining films at a chosen time: the thickness map and the colours of the drained bubble.
plateau_cli_test(view_screenshot_drainage EXIT 0 STDOUT "view draining-bubble: 1 bubble, 1 films.*wrote v.png \\(800x480"
  EXISTS v.png ARGS view --preset draining-bubble --time-s 600 --screenshot v.png --size 800x480 --resolution 16 --quiet)
plateau_view_producer(view_screenshot_drainage)
plateau_view_check(view_check_drainage view_screenshot_drainage screenshot v.png 800x480)
plateau_cli_test(view_time_needs_drainage EXIT 2 STDERR "--time-s: the noise field does not evolve" NOT_EXISTS v.png
  ARGS view 5cell --time-s 60 --screenshot v.png)
plateau_cli_test(view_time_negative EXIT 2 STDERR "--time-s: '-3': must be in" NOT_EXISTS v.png
  ARGS view --preset draining-bubble --time-s -3 --screenshot v.png)
