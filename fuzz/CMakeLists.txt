# fuzz/: libFuzzer targets for every reader of untrusted input (fuzz/README.md).
#
# One line per target: plateau_add_fuzzer(NAME SOURCE [DICT file] SEEDS files...).
#   * Every build: replay_NAME (the target without libFuzzer) and the ctest fuzz.replay.NAME,
#     which runs it once on each seed and on each input in fuzz/regressions/NAME/ (inputs that
#     once made the target fail).
#   * With PLATEAU_BUILD_FUZZERS=ON (clang; scripts/run-sanitizers.sh): fuzz_NAME, the libFuzzer
#     program, and the ctest fuzz.run.NAME (label fuzz), which fuzzes for PLATEAU_FUZZ_SECONDS
#     starting from the seeds; what it finds is written to <build>/fuzz/artifacts/NAME/.
set(PLATEAU_FUZZ_SECONDS 30 CACHE STRING "How long each fuzz.run.* test fuzzes, in seconds")

if(PLATEAU_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PLATEAU_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(PLATEAU_BUILD_FUZZERS)
  # Coverage feedback from the code under test.
  target_compile_options(plateau_core PRIVATE -fsanitize=fuzzer-no-link)
endif()

function(plateau_add_fuzzer name source)
  cmake_parse_arguments(F "" "DICT" "SEEDS" ${ARGN})
  set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds/${name})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  file(MAKE_DIRECTORY ${seeds} ${regressions})
  foreach(s IN LISTS F_SEEDS)
    configure_file(${s} ${seeds}/ COPYONLY)
  endforeach()

  add_executable(replay_${name} ${source} replay_main.cpp)
  target_link_libraries(replay_${name} PRIVATE plateau::core plateau_compile_options)
  add_test(NAME fuzz.replay.${name} COMMAND replay_${name} ${seeds} ${regressions})
  set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS "unit;fuzz_replay")

  if(PLATEAU_BUILD_FUZZERS)
    add_executable(fuzz_${name} ${source})
    target_link_libraries(fuzz_${name} PRIVATE plateau::core plateau_compile_options)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}/)
    file(MAKE_DIRECTORY ${corpus} ${artifacts})
    set(dict "")
    if(F_DICT)
      set(dict -dict=${F_DICT})
    endif()
    add_test(NAME fuzz.run.${name}
      COMMAND fuzz_${name} -max_total_time=${PLATEAU_FUZZ_SECONDS} -max_len=8192 -timeout=20 -rss_limit_mb=4096
              -print_final_stats=1 -artifact_prefix=${artifacts} ${dict} ${corpus} ${seeds} ${regressions})
    math(EXPR timeout "${PLATEAU_FUZZ_SECONDS} * 2 + 120")
    set_tests_properties(fuzz.run.${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
  endif()
endfunction()

# The seeds: the repository's own scenes and meshes (data/, tests/cli/scenes/) and fuzz/seeds/.
file(GLOB _scene_seeds ${PLATEAU_DATA_DIR}/scenes/*.json ${PROJECT_SOURCE_DIR}/tests/cli/scenes/*.json)
file(GLOB _set_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/set_override/*)
# The OFF target reads "OFF text, %%bodies%%, CSV text": the Evolver double bubble in that form.
file(READ ${PLATEAU_DATA_DIR}/evolver/double_bubble_equal.off _off)
file(READ ${PLATEAU_DATA_DIR}/evolver/double_bubble_equal.bodies.csv _csv)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/double_bubble_equal.txt "${_off}\n%%bodies%%\n${_csv}")
file(GLOB _off_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/off_mesh/*)
list(APPEND _off_seeds ${CMAKE_CURRENT_BINARY_DIR}/double_bubble_equal.txt)
# Evolver datafiles and dumps: the shipped ones and those of the reader's tests.
file(GLOB _evolver_seeds ${PLATEAU_DATA_DIR}/evolver/*.fe ${PLATEAU_DATA_DIR}/evolver/*.dmp
     ${PROJECT_SOURCE_DIR}/tests/data/evolver/*.fe ${PROJECT_SOURCE_DIR}/tests/data/evolver/*.dmp)
file(GLOB _mesh_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/mesh_file/*)

plateau_add_fuzzer(scene_json scene_json_fuzzer.cpp DICT ${CMAKE_CURRENT_SOURCE_DIR}/scene.dict SEEDS ${_scene_seeds})
plateau_add_fuzzer(set_override set_override_fuzzer.cpp DICT ${CMAKE_CURRENT_SOURCE_DIR}/scene.dict SEEDS ${_set_seeds})
plateau_add_fuzzer(off_mesh off_mesh_fuzzer.cpp DICT ${CMAKE_CURRENT_SOURCE_DIR}/off.dict SEEDS ${_off_seeds})
plateau_add_fuzzer(evolver_file evolver_file_fuzzer.cpp DICT ${CMAKE_CURRENT_SOURCE_DIR}/evolver.dict SEEDS ${_evolver_seeds})
plateau_add_fuzzer(mesh_file mesh_file_fuzzer.cpp DICT ${CMAKE_CURRENT_SOURCE_DIR}/mesh.dict SEEDS ${_mesh_seeds})
