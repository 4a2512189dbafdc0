# Hostile and careless input, interrupted writes and big jobs: every failure is one error line
# naming the file, key or option and the value, exit status 2, and no file left behind (the
# temporary-file check of run_cli.cmake applies to every test here).
set(_scenes ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(_one_line "^plateau [a-z ]+: error: [^\n]+\n$")

# Nesting 60000 deep under any key, in a file and through --set: refused while parsing (no
# recursion into it), with the limit of common/limits.h.
string(REPEAT "[" 60000 _open)
string(REPEAT "]" 60000 _close)
file(WRITE ${_gen}/deep.json "{\"zzz\":${_open}${_close}}\n")
plateau_cli_test(robust_deep_json_file EXIT 2 STDERR "deep.json: invalid JSON: nested deeper than 64 levels"
  NOT_EXISTS deep.exr deep.png ARGS render ${_gen}/deep.json --size 8x8)
string(REPEAT "[" 50000 _open)
string(REPEAT "]" 50000 _close)
plateau_cli_test(robust_deep_json_set EXIT 2 STDERR "--set: 'camera.position=.*': invalid JSON: nested deeper than 64 levels"
  NOT_EXISTS 5cell.exr ARGS render --preset 5cell --size 8x8 --set "camera.position=${_open}${_close}")

# A camera far outside the scene's coordinate range would reach Embree's ray.valid() assertion.
plateau_cli_test(robust_camera_far_away EXIT 2
  STDERR "preset:double-bubble: camera.position: 1e\\+19 is out of range \\[-1000000000, 1000000000\\]"
  NOT_EXISTS double-bubble.exr double-bubble.png
  ARGS render --preset double-bubble --size 32x18 --set "camera.position=[0,0,1e19]")
plateau_cli_test(robust_camera_at_look_at EXIT 2 STDERR "camera.look_at: is the camera position"
  ARGS render --preset 5cell --size 8x8 --set "camera.position=[0,0,0]" --set "camera.look_at=[0,0,0]")

# Numbers beyond a double: a clear error with line and column, not "internal error".
plateau_cli_test(robust_number_overflow EXIT 2
  STDERR "overflow.json:1:24: invalid JSON: number overflow parsing '1e999'" NOT_EXISTS overflow.exr
  ARGS render ${_scenes}/overflow.json)
plateau_cli_test(robust_number_overflow_set EXIT 2 STDERR "--set: 'camera.fov_deg=1e999': invalid JSON: number overflow"
  ARGS render --preset 5cell --set camera.fov_deg=1e999)

# Output names longer than a file system takes.
string(REPEAT "n" 300 _long)
plateau_cli_test(robust_long_name_render EXIT 2 STDERR "output.png: 'n+\\.\\.\\.n+\\.png': the file name has 304 bytes"
  NOT_EXISTS 5cell.exr ARGS render --preset 5cell --size 8x8 --set output.png=${_long}.png)
plateau_cli_test(robust_long_name_chart EXIT 2 STDERR "--csv: .*the file name has 304 bytes"
  ARGS chart --thickness 0:100:50 --csv ${_long}.csv)
plateau_cli_test(robust_long_name_stress EXIT 2 STDERR "--json: .*the file name has 305 bytes"
  ARGS stress --samples 1000 --json ${_long}.json)
plateau_cli_test(robust_long_directory EXIT 2 STDERR "--exr: .*a directory name is longer than 255 bytes"
  ARGS thickness --cluster 5cell --size 8x8 --exr ${_long}/t.exr)

# Jobs larger than the machine: refused before anything is allocated or created.
plateau_cli_test(robust_thickness_too_large EXIT 2 STDERR "--size: '16384x16384': 268.435456 megapixels; at most 100"
  NOT_EXISTS t.exr ARGS thickness --cluster 5cell --size 16384x16384 --exr t.exr)
# 4096 x 4096 x (401 spectral channels + RGB) needs 54 GB: more than this machine (24 GB) has.
plateau_cli_test(robust_render_out_of_memory EXIT 2
  STDERR "error: the render \\(4096x4096, 401 spectral channels[^)]*\\) needs [0-9.]+ GB of memory, but only [0-9.]+ [GM]B are available\n$"
  NOT_EXISTS big ARGS render --preset 5cell --size 4096x4096 --set output.spectral=true --set render.scheme=full --out big)
plateau_cli_test(robust_render_out_of_memory_huge EXIT 2 STDERR "needs [0-9.]+ GB of memory"
  ARGS render --preset 5cell --size 8192x8192 --set output.spectral=true --set render.scheme=full
       --set "output.aovs=[\"normal\"]")
# The studies check their renders' memory too, before building anything (with the address space
# limited to 400 MB; not under sanitizers, whose shadow memory needs terabytes of it) — not even the
# table of a scheme `study images` compares, which PLATEAU_CACHE_DIR would receive once built.
if(NOT PLATEAU_SANITIZE)
  plateau_cli_shell_test(robust_study_aa_out_of_memory EXIT 2
    STDERR "^plateau study aa: error: the study \\(8000x8000\\) needs [0-9.]+ GB of memory, but only [0-9]+ MB are available\n$"
    SCRIPT "ulimit -v 400000 && exec @PLATEAU@ study aa --preset hypercube --size 8000x8000 --configs 1,1+8")
  plateau_cli_shell_test(robust_study_images_out_of_memory EXIT 2
    STDERR "^plateau study images: error: the study \\(8000x8000, 2 schemes\\) needs [0-9.]+ GB of memory, but only [0-9]+ MB are available\n$"
    NOT_EXISTS i.csv cache
    SCRIPT "ulimit -v 400000 && PLATEAU_CACHE_DIR=cache exec @PLATEAU@ study images --preset hypercube --size 8000x8000 --schemes rgb2,lut --csv i.csv")
endif()
plateau_cli_test(robust_spectral_needs_path_scheme EXIT 2 STDERR "output.spectral: needs a deterministic spectral-path scheme"
  ARGS render --preset 5cell --size 8x8 --set output.spectral=true --set render.scheme=lut)

# Every output name's extension is checked before anything is written.
plateau_cli_test(robust_png_without_extension EXIT 2
  STDERR "output.png: 'x': expected a file name ending in .png \\(it has no extension\\)" NOT_EXISTS 5cell.exr x
  ARGS render --preset 5cell --size 8x8 --set output.png=x)
plateau_cli_test(robust_png_named_exr EXIT 2 STDERR "output.png: 'x.exr': expected a file name ending in .png"
  NOT_EXISTS x.exr 5cell.exr ARGS render --preset 5cell --size 8x8 --set output.png=x.exr)
plateau_cli_test(robust_exr_named_jpg EXIT 2 STDERR "output.exr: 'x.jpg': expected a file name ending in .exr"
  NOT_EXISTS x.jpg 5cell.png ARGS render --preset 5cell --size 8x8 --set output.exr=x.jpg)
plateau_cli_test(robust_ocio_extension EXIT 2 STDERR "output.ocio: 'c.txt': expected a file name ending in .ocio"
  ARGS render --preset 5cell --size 8x8 --set output.ocio=c.txt)
plateau_cli_test(robust_chart_png_named_csv EXIT 2 STDERR "--png: 'c.csv': expected a file name ending in .png"
  NOT_EXISTS c.csv ARGS chart --thickness 0:100:50 --csv c.csv --png c.csv)
plateau_cli_test(robust_export_obj_named_vtp EXIT 2 STDERR "--obj: 'm.vtp': expected a file name ending in .obj"
  ARGS cluster export 5cell --obj m.vtp)

# -o/--output names the image (the PNG beside the EXR); --out is a directory and refuses an
# image file name instead of creating a directory called zz.exr.
plateau_cli_test(robust_out_names_an_image EXIT 2 STDERR "--out: 'zz.exr': --out names a directory.*use -o zz.exr"
  NOT_EXISTS zz.exr ARGS render --preset 5cell --size 8x8 --out zz.exr)
plateau_cli_test(robust_output_exr EXIT 0 STDOUT "wrote EXR zz.exr.*wrote PNG zz.png" EXISTS zz.exr zz.png
  NOT_EXISTS 5cell.exr 5cell.png ARGS render --preset 5cell --size 8x8 --quiet -o zz.exr)
plateau_cli_test(robust_output_png_in_out EXIT 0 EXISTS d/a.png d/a.exr
  ARGS render --preset 5cell --size 8x8 --quiet --out d --output a.png)
plateau_cli_test(robust_output_png_only EXIT 0 EXISTS a.png NOT_EXISTS a.exr
  ARGS render --preset 5cell --size 8x8 --quiet --set output.exr= -o a.png)
plateau_cli_test(robust_output_bad_extension EXIT 2 STDERR "-o/--output: 'a.tif': expected a file name ending in .exr or .png"
  ARGS render --preset 5cell --size 8x8 -o a.tif)
# A failed render does not leave the --out directory it created.
plateau_cli_test(robust_failed_render_leaves_no_directory EXIT 2 STDERR "no_such_mesh.off" NOT_EXISTS out
  ARGS render ${_scenes}/missing_mesh.json --out out/deeper)

# A full disk: writes fail (here through a file-size limit, which needs no privileges) with one
# line naming the file, and leave neither the file nor its temporary. VTK's own XML output
# crashed in ASCII mode and logged pages in binary mode; it now writes through plateau's files.
foreach(mode ascii binary)
  set(_flag "")
  if(mode STREQUAL "ascii")
    set(_flag --ascii)
  endif()
  plateau_cli_shell_test(robust_full_disk_vtp_${mode} EXIT 2 STDERR "^plateau cluster export: error: e.vtp: write failed: File too large\n$"
    NOT_EXISTS e.vtp SCRIPT "trap '' XFSZ && ulimit -f 16 && exec @PLATEAU@ cluster export 5cell --vtp e.vtp ${_flag}")
endforeach()
plateau_cli_shell_test(robust_full_disk_render EXIT 2 STDERR "${_one_line}"
  NOT_EXISTS 5cell.exr 5cell.png plateau.ocio
  SCRIPT "trap '' XFSZ && ulimit -f 16 && exec @PLATEAU@ render --preset 5cell --size 320x180 --quiet --set output.ocio=plateau.ocio")
plateau_cli_shell_test(robust_full_disk_chart EXIT 2 STDERR "${_one_line}" NOT_EXISTS c.csv c.exr
  SCRIPT "trap '' XFSZ && ulimit -f 16 && exec @PLATEAU@ chart --thickness 0:1500:1 --csv c.csv --exr c.exr")
# A real full file system where one can be mounted (root, as in CI); skipped elsewhere.
add_test(NAME cli.robust_full_tmpfs COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/full_tmpfs.sh $<TARGET_FILE:plateau>
  ${PLATEAU_CLI_WORK}/robust_full_tmpfs)
set_tests_properties(cli.robust_full_tmpfs PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 600)

# Interrupted writes: temporaries that a killed process left are removed by the next run that
# writes the same output; those of live processes are not.
plateau_cli_shell_test(robust_stale_temporaries_removed EXIT 0 STDOUT "^kept\n$"
  EXISTS 5cell.exr 5cell.png
  SCRIPT "touch .5cell.tmp-99999999-0.exr .5cell.tmp-99999999-4.png && @PLATEAU@ render --preset 5cell --size 8x8 --quiet >/dev/null && touch .keep.tmp-1-0.exr && @PLATEAU@ render --preset 5cell --size 8x8 --quiet -o keep.exr > /dev/null && test -e .keep.tmp-1-0.exr && rm .keep.tmp-1-0.exr && echo kept")
# SIGINT / SIGTERM during a render: the process ends with the signal and leaves no file.
# (A background job of sh starts with SIGINT ignored, which plateau respects: env restores the
# default first.)
foreach(sig INT TERM)
  if(sig STREQUAL "INT")
    set(_status 130)
  else()
    set(_status 143)
  endif()
  plateau_cli_shell_test(robust_sig${sig}_leaves_nothing EXIT 0 STDOUT "^status=${_status}\n$"
    NOT_EXISTS 120cell.exr 120cell.png
    SCRIPT "env --default-signal=${sig} @PLATEAU@ render --preset 120cell --size 1920x1080 --quiet --set render.scheme=full --set render.samples_per_pixel=4 > /dev/null 2>&1 & pid=$! && sleep 1 && kill -${sig} $pid && wait $pid || echo status=$?")
endforeach()

# Sequences: --frames 0 is an error; resume reuses only complete frames made with the same
# settings and says how many it reused and re-rendered.
plateau_cli_test(robust_frames_zero EXIT 2 STDERR "--frames: '0': must be in \\[1, 100000\\]"
  NOT_EXISTS hypercube.exr hypercube.png ARGS render --preset hypercube --size 8x8 --frames 0)
add_test(NAME cli.robust_frames_resume COMMAND ${CMAKE_COMMAND} -DPLATEAU=$<TARGET_FILE:plateau>
  -DWORKDIR=${PLATEAU_CLI_WORK}/robust_frames_resume -P ${CMAKE_CURRENT_SOURCE_DIR}/frames_resume.cmake)
set_tests_properties(cli.robust_frames_resume PROPERTIES LABELS cli)

# Messages: one line even for a key with a newline; windows errors keep the file name.
plateau_cli_test(robust_key_with_newline EXIT 2 STDERR "^plateau render: error: preset:5cell: camera\\.fo\\\\nv: unknown key[^\n]*\n$"
  ARGS render --preset 5cell --size 8x8 "--set" "camera.fo\nv=30")
plateau_cli_test(robust_window_error_names_file EXIT 2
  STDERR "bad_window.json: environment.windows\\[0\\].wall: 'ceiling' is not one of back, front, left, right"
  ARGS render ${_scenes}/bad_window.json)

# An OFF polygon of 1e6 vertices (the limit) is checked for repeated vertices in linear time
# (the quadratic check took 4.2 s for 1e5 vertices, so about 7 minutes for this one, beyond the
# test's timeout); the repeat at its end is found.
add_test(NAME cli.robust_off_large_polygon COMMAND /bin/sh -c
  "(echo OFF && echo 999999 1 0 && seq 0 999998 | awk '{print $1, $1 % 7, 0}' && echo 1000000 $(seq -s ' ' 0 999998) 0) > ${_gen}/polygon.off && $<TARGET_FILE:plateau> cluster info ${_gen}/polygon.off 2>&1")
set_tests_properties(cli.robust_off_large_polygon PROPERTIES LABELS cli TIMEOUT 240
  PASS_REGULAR_EXPRESSION "polygon.off:1000002: face 0: vertex 0 appears twice")

# The chart validates every option before its work: a huge range and a NaN angle fail at once.
plateau_cli_test(robust_chart_validates_first EXIT 2 STDERR "--thickness: '0:1e6:1e-2': 100000001 thicknesses; at most 200000"
  TIMEOUT 120 ARGS chart --thickness 0:1e6:1e-2 --angles nan --csv c.csv)
plateau_cli_test(robust_chart_nan_angle EXIT 2 STDERR "--angles: 'nan'" TIMEOUT 120
  ARGS chart --thickness 0:1500:1 --angles nan --csv c.csv)
