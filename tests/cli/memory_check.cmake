# cmake -P helper: runs `plateau render` and checks its memory line, "memory: peak P resident,
# U more than before rendering (estimated E)": the estimate the render was checked against
# (render_memory_bytes) holds what the render used (U <= E), and is not far above it
# (E - 16 MB <= MAX_RATIO * U; 16 MB is the estimate's allowance for what does not grow with
# the image).
#   -DCMD=<@@-separated command>  -DWORKDIR=<dir, emptied first>  -DMAX_RATIO=<number>
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORKDIR}")
file(MAKE_DIRECTORY "${WORKDIR}")
string(REPLACE "@@" ";" CMD "${CMD}")
execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err WORKING_DIRECTORY "${WORKDIR}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "exit status ${rc}\n${out}\n${err}")
endif()
if(NOT out MATCHES "memory: peak [0-9]+ MB resident, ([0-9]+) MB more than before rendering \\(estimated ([0-9]+) MB\\)")
  message(FATAL_ERROR "no memory line (in MB) in the output:\n${out}")
endif()
set(used ${CMAKE_MATCH_1})
set(estimated ${CMAKE_MATCH_2})
if(used GREATER estimated)
  message(FATAL_ERROR "the render used ${used} MB, more than the ${estimated} MB estimated\n${out}")
endif()
math(EXPR above "${estimated} - 16")
# MAX_RATIO * used, in tenths (cmake's math is integer).
string(REGEX REPLACE "^([0-9]+)\\.([0-9])$" "\\1\\2" ratio10 "${MAX_RATIO}")
math(EXPR limit10 "${ratio10} * ${used}")
math(EXPR above10 "${above} * 10")
if(above10 GREATER limit10)
  message(FATAL_ERROR "the estimate (${estimated} MB) is more than ${MAX_RATIO} times the ${used} MB used, "
                      "plus 16 MB\n${out}")
endif()
message(STATUS "used ${used} MB, estimated ${estimated} MB")
