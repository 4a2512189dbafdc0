# Surface Evolver files on the command line: cluster info / export / view of dumps and datafiles,
# open films (wire frames), bad Evolver input (exit 2, file and line named), and
# `plateau cluster evolve` end to end with Evolver (when installed) and with fake Evolvers that
# fail, hang or write nothing (exit 2, Evolver's last lines quoted, no output file).

set(_ev ${PLATEAU_DATA_DIR}/evolver)
set(_evt ${PROJECT_SOURCE_DIR}/tests/data/evolver)
set(_evbad ${CMAKE_CURRENT_BINARY_DIR}/evolver_bad)
file(MAKE_DIRECTORY ${_evbad})

# --- dumps and datafiles: what cluster info reports -------------------------------------------
plateau_cli_test(evolver_info_cluster5 EXIT 0
  STDOUT "regions        6 \\(5 bounded.*borders        14 Plateau.*vertices       7 four-fold.*evolver        dump of cluster5.fe \\(LINEAR\\): 5558 vertices, 17054 edges, 11502 faces, 5 bodies.*energy 30.188536117547[0-9]*, scale.*body  region  target_volume[^\n]*\n +1 +1 +0.6 +0.60000000000656"
  ARGS cluster info ${_ev}/cluster5.dmp)
plateau_cli_test(evolver_info_cluster5_json EXIT 0
  STDOUT "\"total_area\": 30\\.18853611754[0-9]*,\n  \"free_edges\": \\{\n    \"count\": 0,.*\"target_volume\": 0.6,.*\"area\": [0-9.]+,.*\"evolver\": \\{\n    \"file\": \"[^\"]*cluster5.dmp\",\n    \"kind\": \"dump\",\n    \"datafile\": \"cluster5.fe\",\n    \"model\": \"linear\",\n    \"energy\": 30\\.188536117547[89][0-9]*,"
  ARGS cluster info ${_ev}/cluster5.dmp --json)
# An open film: no bodies, its two rings are free edges, no border angles.
plateau_cli_test(evolver_info_open_catenoid EXIT 0
  STDOUT "regions        1 \\(0 bounded.*films          1 \\(1 open: air on both sides\\).*free edges     48, total length 14\\.47401[0-9]* .*border angles  \\(no borders"
  ARGS cluster info ${_evt}/cat_open.dmp)
# A frame film: angles measured where three films meet, all of them open.
plateau_cli_test(evolver_info_cube_frame EXIT 0
  STDOUT "films          13 \\(13 open: air on both sides\\).*borders        12 .*vertices       4 .*free edges     96, total length 24 .*border angles  288 sectors: min 11[0-9.]+  median 1(19|20)\\.[0-9]+  max 12[0-9.]+ deg"
  ARGS cluster info ${_ev}/cubeframe.dmp)
# A datafile: faces split as Evolver splits them, the READ section not run (and said so).
plateau_cli_test(evolver_info_datafile EXIT 0
  STDOUT "evolver        datafile \\(LINEAR\\): 9 vertices, 13 edges, 6 faces, 1 bodies.*parameters height = 1.5.*note           6 faces of more than three edges were split at the mean of their vertices.*note           the READ section \\(commands\\) was not run"
  ARGS cluster info ${_evt}/skew_box.fe)
# Exports of an open film, read back by every reader.
plateau_cli_test(evolver_export_open EXIT 0 STDOUT "wrote cat.vtp: 1536 triangles, 1 films.*wrote cat.off and cat.bodies.csv.*wrote cat.ply.*wrote cat.obj"
  EXISTS cat.vtp cat.off cat.bodies.csv cat.ply cat.obj
  ARGS cluster export ${_ev}/catenoid.dmp --vtp cat.vtp --off cat.off --ply cat.ply --obj cat.obj)
set_tests_properties(cli.evolver_export_open PROPERTIES FIXTURES_SETUP evolver_export_open)
foreach(ext off ply obj)
  add_test(NAME cli.evolver_reload_open_${ext} COMMAND $<TARGET_FILE:plateau> cluster info cat.${ext}
           WORKING_DIRECTORY ${PLATEAU_CLI_WORK}/evolver_export_open)
  set_tests_properties(cli.evolver_reload_open_${ext} PROPERTIES FIXTURES_REQUIRED evolver_export_open LABELS cli
    PASS_REGULAR_EXPRESSION "films          1 \\(1 open: air on both sides\\).*free edges     96, total length")
endforeach()
# The view shows open films (its checks: every panel has content).
plateau_cli_test(view_screenshot_open_film EXIT 0 STDOUT "catenoid.dmp: 0 bubbles, 1 films.*wrote v.png"
  EXISTS v.png ARGS view ${_ev}/catenoid.dmp --screenshot v.png --size 900x520 --schemes gauss8)
plateau_view_producer(view_screenshot_open_film)
plateau_view_check(view_check_open_film view_screenshot_open_film screenshot v.png 900x520)
# A z-up Evolver file stands up in the view as in render (cluster.up); named clusters are y-up.
plateau_cli_test(view_up_z_file EXIT 0 STDOUT "catenoid.dmp: 0 bubbles, 1 films.*wrote v.png"
  EXISTS v.png ARGS view ${_ev}/catenoid.dmp --up z --screenshot v.png --size 900x520)
plateau_view_producer(view_up_z_file)
# --up turns the file: the angles of incidence from the camera, and so every scheme's per-vertex
# error, differ from the y-up view of the same file (an ignored --up would print the same line).
plateau_cli_shell_test(view_up_z_turns_the_file EXIT 0 STDOUT "^turned\n$"
  SCRIPT "@PLATEAU@ view ${_ev}/catenoid.dmp --up z --screenshot z.png --size 600x350 | grep 'dE00 per vertex' > z.txt && @PLATEAU@ view ${_ev}/catenoid.dmp --up y --screenshot y.png --size 600x350 | grep 'dE00 per vertex' > y.txt && test -s y.txt && ! cmp -s y.txt z.txt && echo turned")
set_tests_properties(cli.view_up_z_turns_the_file PROPERTIES LABELS "cli;view")
plateau_cli_test(view_up_named_cluster EXIT 2 STDERR "--up: 'z': applies only to a cluster file" NOT_EXISTS v.png
  ARGS view hypercube --up z --screenshot v.png)
plateau_cli_test(view_up_bad_axis EXIT 2 STDERR "--up: 'w': expected x, y or z" NOT_EXISTS v.png
  ARGS view ${_ev}/catenoid.dmp --up w --screenshot v.png)

# --- bad Evolver files: exit 2, the file and line named ---------------------------------------
set(_head "vertices\n1 0 0 0\n2 1 0 0\n3 0 1 0\nedges\n1 1 2\n2 2 3\n3 3 1\n")
file(WRITE ${_evbad}/truncated.fe "${_head}faces\n")
file(WRITE ${_evbad}/missing_vertex.fe "vertices\n1 0 0 0\n2 1 0 0\nedges\n1 1 2\n2 2 7\n")
file(WRITE ${_evbad}/open_loop.fe "${_head}faces\n1 1 -2 3\n")
file(WRITE ${_evbad}/unknown_keyword.fe "// a typo in the model keyword\nQUADRATC\n${_head}faces\n1 1 2 3\n")
file(WRITE ${_evbad}/torus.fe "TORUS\nperiods\n1 0 0\n0 1 0\n0 0 1\n${_head}faces\n1 1 2 3\n")
file(WRITE ${_evbad}/formula.fe "boundary 1 parameters 1\nx1: cos(p1)\nx2: sin(p1)\nx3: zfix\nvertices\n1 0 boundary 1\n")
foreach(bad
    "truncated|truncated\\.fe:9: the faces section is empty: the file ends there \\(truncated\\?\\)"
    "missing_vertex|missing_vertex\\.fe:6: edge 2: vertex 7 is not defined"
    "open_loop|open_loop\\.fe:10: face 1: the edge loop does not close: edge 1 ends at vertex 2 but the next edge -2 starts at vertex 3"
    "unknown_keyword|unknown_keyword\\.fe:2: unknown keyword 'quadratc' in the top section \\(did you mean 'quadratic'\\?\\)"
    "torus|torus\\.fe:1: the torus model \\(TORUS\\) is not supported"
    "formula|formula\\.fe:6: vertex 1 is on boundary 1, whose formula X3 \\(line 4\\) Plateau cannot evaluate: 'zfix'.*plateau cluster evolve formula\\.fe")
  string(FIND "${bad}" "|" _bar)
  string(SUBSTRING "${bad}" 0 ${_bar} _name)
  math(EXPR _bar "${_bar} + 1")
  string(SUBSTRING "${bad}" ${_bar} -1 _regex)
  plateau_cli_test(evolver_error_${_name} EXIT 2 STDERR "^plateau cluster info: error: [^\n]*${_regex}[^\n]*\n$"
    ARGS cluster info ${_evbad}/${_name}.fe)
endforeach()
plateau_cli_test(evolver_error_export_no_output EXIT 2 STDERR "open_loop\\.fe:10: face 1: the edge loop does not close"
  NOT_EXISTS x.vtp ARGS cluster export ${_evbad}/open_loop.fe --vtp x.vtp)

# --- cluster evolve with fake Evolvers: every failure is one line, exit 2, no output ----------
set(_fake ${CMAKE_CURRENT_BINARY_DIR}/fake_evolver)
file(MAKE_DIRECTORY ${_fake})
file(WRITE ${_fake}/error.sh "#!/bin/sh\necho 'Surface Evolver Version 2.70 (a fake).'\necho 'Enter command: '\necho 'ERROR 9999: the fake Evolver refuses this datafile' >&2\nexit 3\n")
file(WRITE ${_fake}/hang.sh "#!/bin/sh\necho '  1. area:  1.5 energy:  1.5  scale: 0.2'\nexec sleep 60\n")
file(WRITE ${_fake}/nodump.sh "#!/bin/sh\necho 'done, but no dump'\nexit 0\n")
foreach(s error hang nodump)
  file(CHMOD ${_fake}/${s}.sh PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endforeach()
plateau_cli_test(evolve_fake_error EXIT 2
  STDERR "plateau cluster evolve: error: evolver: [^\n]*skew_box\\.fe: Evolver exited with status 3 \\(a datafile or command error\\); Evolver's last lines: ERROR 9999: the fake Evolver refuses this datafile\n$"
  NOT_EXISTS out.dmp ARGS cluster evolve ${_evt}/skew_box.fe --evolver ${_fake}/error.sh --dump out.dmp)
plateau_cli_test(evolve_fake_timeout EXIT 2
  STDERR "Evolver did not finish within the timeout of 1 s and was stopped; Evolver's last lines: 1\\. area:  1\\.5 energy:  1\\.5  scale: 0\\.2\n$"
  NOT_EXISTS out.dmp ARGS cluster evolve ${_evt}/skew_box.fe --evolver ${_fake}/hang.sh --timeout 1 --dump out.dmp --quiet)
plateau_cli_test(evolve_fake_no_dump EXIT 2 STDERR "Evolver finished without writing the dump [^\n]*; Evolver's last lines: done, but no dump\n$"
  NOT_EXISTS out.dmp ARGS cluster evolve ${_evt}/skew_box.fe --evolver ${_fake}/nodump.sh --dump out.dmp --quiet)
plateau_cli_test(evolve_missing_evolver EXIT 2 STDERR "cannot run Evolver '[^']*no-such-evolver': No such file or directory \\(install Surface Evolver"
  NOT_EXISTS out.dmp ARGS cluster evolve ${_evt}/skew_box.fe --evolver ${_fake}/no-such-evolver --dump out.dmp)
plateau_cli_test(evolve_missing_datafile EXIT 2 STDERR "cluster evolve: 'missing\\.fe': no such datafile"
  ARGS cluster evolve missing.fe)
plateau_cli_test(evolve_bad_timeout EXIT 2 STDERR "timeout: '0': expected seconds in \\(0, 1e6.\n$"
  ARGS cluster evolve ${_evt}/skew_box.fe --timeout 0)
# A scene whose datafile Evolver must evolve: the failure of PLATEAU_EVOLVER stops the render.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/evolve_scene.json
  "{\"camera\": {\"width\": 48, \"height\": 32}, \"cluster\": {\"name\": \"${_evt}/skew_box.fe\", \"evolve\": \"g 5; r; g 5\"},\n \"render\": {\"progress\": false}, \"output\": {\"exr\": \"\", \"png\": \"evolved.png\"}}\n")
plateau_cli_test(render_evolve_fake_error EXIT 2 STDERR "Evolver exited with status 3 [^\n]*ERROR 9999"
  NOT_EXISTS evolved.png ARGS render ${CMAKE_CURRENT_BINARY_DIR}/evolve_scene.json)
set_tests_properties(cli.render_evolve_fake_error PROPERTIES ENVIRONMENT "PLATEAU_EVOLVER=${_fake}/error.sh")

# --- cluster evolve with Surface Evolver itself
# (A ';' in the arguments is written '<semicolon>' (run_cli.cmake); in the expected output a
# '.' matches it: CMake's lists would split at a bare ';'.) (the set-up installs evolver-nox) ---------------
find_program(PLATEAU_EVOLVER_PROGRAM NAMES evolver-nox-d)
if(PLATEAU_EVOLVER_PROGRAM)
  # Evolver's own area and volume beside Plateau's reading of Evolver's dump: equal to rounding.
  plateau_cli_test(evolve_skew_box EXIT 0
    STDOUT "cluster        skew_box\\.fe: Surface Evolver dump of skew_box\\.fe.*evolved by [^\n]* with: g 5. r. g 5\n.*total area: Evolver [0-9.]+, Plateau [0-9.]+ \\(relative difference (0|[0-9.]+e-(09|1[0-9]))\\).*\n +1 +1 +2\\.2 +2\\.[0-9]+ +2\\.[0-9]+ +(0|[0-9.]+e-(09|1[0-9])) .*wrote out\\.dmp"
    STDERR "evolver: running [^\n]*evolver-nox-d on [^\n]*skew_box\\.fe: g 5. r. g 5\nevolver: +5\\. area: .*evolver: Vertices: "
    EXISTS out.dmp ARGS cluster evolve ${_evt}/skew_box.fe --commands "g 5<semicolon> r<semicolon> g 5" --dump out.dmp)
  plateau_cli_test(evolve_skew_box_json EXIT 0
    STDOUT "\"evolver\": \\{.*\"total_area\": [0-9.]+,.*\"run\": \\{\n      \"program\": \"evolver-nox-d\",.*\"commands\": \"g 5. r. g 5\""
    ARGS cluster evolve ${_evt}/skew_box.fe --commands "g 5<semicolon> r<semicolon> g 5" --json --quiet)
  plateau_cli_test(evolve_command_error EXIT 2
    STDERR "Evolver exited with status [0-9]+ \\(a datafile or command error\\); Evolver's last lines: [^\n]*\\(commands\\) Line 1:[^\n]*syntax error"
    NOT_EXISTS out.dmp ARGS cluster evolve ${_evt}/skew_box.fe --commands "g 5<semicolon> no_such_command 3" --dump out.dmp --quiet)
  plateau_cli_test(evolve_datafile_error EXIT 2
    STDERR "Evolver exited with status [0-9]+ [^\n]*Edge 2: vertex 7 is not defined"
    NOT_EXISTS out.dmp ARGS cluster evolve ${_evbad}/missing_vertex.fe --dump out.dmp --quiet)
  plateau_cli_test(render_evolve_scene EXIT 0 EXISTS evolved.png ARGS render ${CMAKE_CURRENT_BINARY_DIR}/evolve_scene.json)
endif()
