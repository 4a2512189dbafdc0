# cmake -P: a sequence is resumed only from frames that are complete and were made with the same
# settings (plateau:settings_hash in each file), and the command says how many it reused and why
# it re-rendered the others.   -DPLATEAU=<program> -DWORKDIR=<dir (emptied first)>
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORKDIR}")
file(MAKE_DIRECTORY "${WORKDIR}")
set(base render --preset hypercube --size 24x16 --quiet --frames 3 --rotate4d-per-frame xw:1)

function(run expect_regex)
  execute_process(COMMAND ${PLATEAU} ${base} ${ARGN} WORKING_DIRECTORY "${WORKDIR}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "${expect_regex}")
    string(REPLACE ";" " " shown "${ARGN}")
    message(FATAL_ERROR "plateau ${shown}: exit ${rc}, expected output matching '${expect_regex}'\n${out}\n${err}")
  endif()
endfunction()

run("3 frames \\(3 to render: 3 missing; 0 reused\\).*done: 3 frames rendered, 0 reused")
run("3 frames \\(0 to render; 3 reused\\).*done: 0 frames rendered, 3 reused")
# --threads and --quiet do not change the pixels: still reused.
run("\\(0 to render; 3 reused\\)" --threads 1)
# A truncated frame (the first 100 bytes of a real one) and a missing PNG are re-rendered.
file(READ "${WORKDIR}/hypercube.0002.exr" head LIMIT 100 HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "\\\\x\\1" head "${head}")
file(REMOVE "${WORKDIR}/hypercube.0002.exr" "${WORKDIR}/hypercube.0003.png")
execute_process(COMMAND printf "${head}" OUTPUT_FILE "${WORKDIR}/hypercube.0002.exr")
file(SIZE "${WORKDIR}/hypercube.0002.exr" size)
if(NOT size EQUAL 100)
  message(FATAL_ERROR "could not truncate the frame (size ${size})")
endif()
run("\\(2 to render: 1 missing, 1 incomplete; 1 reused\\)")
# Other settings: every frame is re-rendered.
run("\\(3 to render: 3 made with other settings; 0 reused\\)" --set render.scheme=rgb2)
run("\\(0 to render; 3 reused\\)" --set render.scheme=rgb2)
run("\\(3 to render: 3 made with other settings; 0 reused\\)" --set render.scheme=rgb2 --drift 0.01)
run("\\(3 to render: --overwrite; 0 reused\\)" --set render.scheme=rgb2 --drift 0.01 --overwrite)
file(GLOB leftovers "${WORKDIR}/.*.tmp-*")
if(leftovers)
  message(FATAL_ERROR "temporary files left behind: ${leftovers}")
endif()
