# cmake -P helper: `plateau --version` names the sources it was built from — the same git
# describe as the source tree has now, by the build's own plateau_git_describe (a commit made,
# or a file edited, since the last build shows up here until the next build). Prints "version: skipped"
# (the test's SKIP_REGULAR_EXPRESSION) when git cannot describe the tree (no git, not a checkout).
#   -DPLATEAU=<program> -DGIT=<git or empty> -DSOURCE_DIR=<dir>
cmake_minimum_required(VERSION 3.25)
include("${SOURCE_DIR}/cmake/GitDescribe.cmake")
plateau_git_describe(describe "${GIT}" "${SOURCE_DIR}")
if(describe STREQUAL "")
  message("version: skipped: git cannot describe ${SOURCE_DIR}, nothing to compare the version with")
  return()
endif()
execute_process(COMMAND "${PLATEAU}" --version RESULT_VARIABLE rc OUTPUT_VARIABLE out OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plateau --version exited with ${rc}")
endif()
if(NOT out MATCHES "^plateau [0-9]+\\.[0-9]+\\.[0-9]+ \\((.*)\\)$")
  message(FATAL_ERROR "plateau --version printed '${out}', expected 'plateau X.Y.Z (DESCRIBE)'")
endif()
if(NOT CMAKE_MATCH_1 STREQUAL describe)
  message(FATAL_ERROR "plateau --version names '${CMAKE_MATCH_1}', the sources are '${describe}'")
endif()
