# notebooks_cpp/: literate C++ notebooks. Each NN_topic.cpp is built into bin/nb_NN_topic, run
# by ctest with --fast (a few seconds), and writes NN_topic.ipynb (+ .html when jupyter
# nbconvert is installed). `cmake --build build --target notebooks` runs them with the full
# settings in build/notebooks_cpp/full/ and copies the .ipynb files into notebooks_cpp/ (the
# committed notebooks; their figures are embedded, so no PNG is copied).
add_library(plateau_notebook STATIC notebook.cpp nb_colour.cpp)
target_include_directories(plateau_notebook PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plateau_notebook PUBLIC plateau::core plateau::viz nlohmann_json::nlohmann_json
  PRIVATE plateau_compile_options)

set(PLATEAU_NOTEBOOKS
  01_thin_film_optics
  02_interference_colours
  03_sampling_schemes
  04_clusters
  05_rendering
  06_beyond_the_paper
  07_drainage
  )
find_program(PLATEAU_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(_regen "")
set(_full ${CMAKE_CURRENT_BINARY_DIR}/full)
foreach(nb IN LISTS PLATEAU_NOTEBOOKS)
  add_executable(nb_${nb} ${nb}.cpp)
  target_link_libraries(nb_${nb} PRIVATE plateau_notebook plateau_compile_options)
  target_compile_definitions(nb_${nb} PRIVATE PLATEAU_NOTEBOOK_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/${nb}.cpp")
  set(outdir ${CMAKE_CURRENT_BINARY_DIR}/out)
  add_test(NAME notebook.${nb} COMMAND nb_${nb} --fast --out ${outdir})
  set_tests_properties(notebook.${nb} PROPERTIES LABELS notebook TIMEOUT 300)
  if(PLATEAU_PYTHON3)
    add_test(NAME notebook.${nb}.valid_ipynb
      COMMAND ${PLATEAU_PYTHON3} -c "import nbformat; nb = nbformat.read('${outdir}/${nb}.ipynb', 4); nbformat.validate(nb); assert nb.metadata.plateau.failures == 0"
      )
    set_tests_properties(notebook.${nb}.valid_ipynb PROPERTIES LABELS notebook DEPENDS notebook.${nb}
      FIXTURES_REQUIRED nb_${nb})
    set_tests_properties(notebook.${nb} PROPERTIES FIXTURES_SETUP nb_${nb})
  endif()
  list(APPEND _regen COMMAND nb_${nb} --out ${_full}
                     COMMAND ${CMAKE_COMMAND} -E copy ${_full}/${nb}.ipynb ${CMAKE_CURRENT_SOURCE_DIR}/${nb}.ipynb)
endforeach()
add_custom_target(notebooks ${_regen} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "Regenerating the committed notebooks (full settings)")

# A notebook whose expectation is missed must fail: run notebook 1 with one expectation
# deliberately wrong (--expect-fail-check) and require exit status 1 and a MISMATCH line.
add_test(NAME notebook.fails_on_missed_expectation
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:nb_01_thin_film_optics>
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/expect_fail_check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
set_tests_properties(notebook.fails_on_missed_expectation PROPERTIES LABELS notebook TIMEOUT 120)
