# Command-line behaviour of `plateau`: exit statuses, error lines, and the files written.
#
# plateau_cli_test(<name> EXIT <n> [STDOUT <regex>] [STDERR <regex>] [EXISTS files...]
#                  [NOT_EXISTS files...] ARGS <plateau arguments...>)
# Each test runs in its own empty directory ${PLATEAU_CLI_WORK}/<name>; relative file names in
# ARGS, EXISTS and NOT_EXISTS are relative to it.
set(PLATEAU_CLI_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)

function(plateau_cli_test name)
  cmake_parse_arguments(T "" "EXIT;STDOUT;STDERR" "EXISTS;NOT_EXISTS;ARGS;LABELS" ${ARGN})
  set(dir ${PLATEAU_CLI_WORK}/${name})
  set(exists "")
  foreach(f IN LISTS T_EXISTS)
    list(APPEND exists ${dir}/${f})
  endforeach()
  set(not_exists "")
  foreach(f IN LISTS T_NOT_EXISTS)
    list(APPEND not_exists ${dir}/${f})
  endforeach()
  # Lists travel to the script joined with "@@" (semicolons would split the test command).
  list(JOIN T_ARGS "@@" cmd)
  set(cmd "$<TARGET_FILE:plateau>@@${cmd}")
  list(JOIN exists "@@" exists)
  list(JOIN not_exists "@@" not_exists)
  set(args -DCMD=${cmd} -DEXPECT_EXIT=${T_EXIT} -DWORKDIR=${dir} -DMUST_EXIST=${exists} -DMUST_NOT_EXIST=${not_exists})
  if(DEFINED T_STDOUT)
    list(APPEND args "-DSTDOUT_REGEX=${T_STDOUT}")
  endif()
  if(DEFINED T_STDERR)
    list(APPEND args "-DSTDERR_REGEX=${T_STDERR}")
  endif()
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} ${args} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  set(labels cli ${T_LABELS})
  set_tests_properties(cli.${name} PROPERTIES LABELS "${labels}")
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/basics.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/render.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/display.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cluster.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/mpi.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/view.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sampling.cmake)
