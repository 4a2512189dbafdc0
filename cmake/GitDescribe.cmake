# plateau_git_describe(<var> <git> <dir>): <var> = `git describe --always --dirty --tags` of
# <dir>, or "" where that fails (no git, not a checkout). One definition for the build, which
# writes it into common/version.h, and for the test that checks `plateau --version` against it
# (tests/cli/version_check.cmake includes this file).
#
# Run as a script (cmake -P, at every build) with -DOUT: writes OUT from IN
# (core/common/version.h.in) with PLATEAU_GIT_DESCRIBE, "unknown" where git cannot describe the
# tree. configure_file leaves OUT untouched while its text is the same, so only a new commit, or
# the tree turning dirty or clean, recompiles the few files that include it — and the version
# that `plateau --version` prints and the images' metadata carry is always that of the sources
# built.
# Inputs: -DSOURCE_DIR=<dir> -DGIT_EXECUTABLE=<git or empty> -DPROJECT_VERSION=<x.y.z>
#         -DIN=<version.h.in> -DOUT=<version.h>
cmake_minimum_required(VERSION 3.25)
function(plateau_git_describe var git dir)
  set(describe "")
  if(git)
    execute_process(COMMAND "${git}" describe --always --dirty --tags WORKING_DIRECTORY "${dir}"
      RESULT_VARIABLE rc OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(NOT rc EQUAL 0)
      set(describe "")
    endif()
  endif()
  set(${var} "${describe}" PARENT_SCOPE)
endfunction()

if(DEFINED OUT)
  plateau_git_describe(PLATEAU_GIT_DESCRIBE "${GIT_EXECUTABLE}" "${SOURCE_DIR}")
  if(PLATEAU_GIT_DESCRIBE STREQUAL "")
    set(PLATEAU_GIT_DESCRIBE "unknown")
  endif()
  configure_file("${IN}" "${OUT}" @ONLY)
endif()
