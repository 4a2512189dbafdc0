# cmake -P script, run at every build: writes OUT from IN (core/common/version.h.in) with
# PLATEAU_GIT_DESCRIBE = `git describe --always --dirty --tags` of SOURCE_DIR, "unknown" where
# that fails (no git, not a checkout). configure_file leaves OUT untouched while its text is
# the same, so only a new commit, or the tree turning dirty or clean, recompiles the few files
# that include it — and the version that `plateau --version` prints and the images' metadata
# carry is always that of the sources built.
# Inputs: -DSOURCE_DIR=<dir> -DGIT_EXECUTABLE=<git or empty> -DPROJECT_VERSION=<x.y.z>
#         -DIN=<version.h.in> -DOUT=<version.h>
cmake_minimum_required(VERSION 3.25)
set(PLATEAU_GIT_DESCRIBE "unknown")
if(GIT_EXECUTABLE)
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --tags
    WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE describe
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rc EQUAL 0 AND NOT describe STREQUAL "")
    set(PLATEAU_GIT_DESCRIBE "${describe}")
  endif()
endif()
configure_file("${IN}" "${OUT}" @ONLY)
