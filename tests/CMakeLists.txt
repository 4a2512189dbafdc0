# tests/: GoogleTest suites mirroring core/ (one binary per core module), registered with ctest.
include(GoogleTest)

function(plateau_add_test_suite name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE plateau::core plateau_compile_options GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PLATEAU_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# The sanitizer job preloads this library into its tests (support/keep_libraries_loaded.c). It is
# not instrumented: it is also preloaded into the programs the tests start (sh, mpirun, Xvfb).
if(PLATEAU_SANITIZE)
  add_library(plateau_keep_libraries_loaded SHARED support/keep_libraries_loaded.c)
  target_compile_options(plateau_keep_libraries_loaded PRIVATE -fno-sanitize=all)
  target_link_options(plateau_keep_libraries_loaded PRIVATE -fno-sanitize=all)
  set_target_properties(plateau_keep_libraries_loaded PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
endif()

plateau_add_test_suite(test_common common/parse_test.cpp common/json_reader_test.cpp common/statistics_test.cpp)
plateau_add_test_suite(test_optics optics/thin_film_test.cpp optics/film_model_test.cpp optics/ior_test.cpp
  optics/stress_test.cpp)
plateau_add_test_suite(test_colour colour/cie_test.cpp colour/colorimetry_test.cpp colour/delta_e_test.cpp)
plateau_add_test_suite(test_spectral spectral/scheme_test.cpp spectral/chart_test.cpp spectral/film_kernel_test.cpp
  spectral/schemes_more_test.cpp spectral/study_test.cpp spectral/table_cache_test.cpp
  spectral/designed_test.cpp spectral/scheme_registry_test.cpp)
target_compile_definitions(test_spectral PRIVATE PLATEAU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_spectral PRIVATE TBB::tbb)
plateau_add_test_suite(test_io io/image_io_test.cpp io/ocio_test.cpp io/atomic_file_test.cpp)
plateau_add_test_suite(test_vertex_colours render/vertex_colours_test.cpp)
plateau_add_test_suite(test_render render/environment_test.cpp render/ray_tracer_test.cpp render/renderer_test.cpp render/animation_test.cpp
  render/aov_test.cpp render/scene_tables_test.cpp render/stereo_test.cpp render/scene_file_test.cpp
  render/pixel_samples_test.cpp)
plateau_add_test_suite(test_geometry geometry/polytope_test.cpp geometry/intersect_test.cpp geometry/bubbles_test.cpp
  geometry/mesh_test.cpp geometry/symmetry_test.cpp geometry/evolver_test.cpp geometry/mesh_formats_test.cpp
  geometry/planar_cluster_test.cpp)
# Surface Evolver's example datafiles (Debian's evolver-doc, which the set-up installs): every
# one is read, or refused with one line (geometry/evolver_test.cpp).
find_path(PLATEAU_EVOLVER_EXAMPLES cube.fe PATHS /usr/share/doc/evolver/examples /usr/share/doc/evolver/fe NO_DEFAULT_PATH)
if(PLATEAU_EVOLVER_EXAMPLES)
  target_compile_definitions(test_geometry PRIVATE PLATEAU_EVOLVER_EXAMPLES="${PLATEAU_EVOLVER_EXAMPLES}")
endif()
plateau_add_test_suite(test_thickness thickness/thickness_field_test.cpp thickness/drainage_test.cpp
                       thickness/gradient_noise_test.cpp)
target_link_libraries(test_thickness PRIVATE TBB::tbb)
target_link_libraries(test_spectral PRIVATE TBB::tbb)

# Command-line behaviour of the `plateau` program (exit codes, error lines, outputs).
add_subdirectory(cli)

# Every project C++ file is formatted as .clang-format says.
find_program(PLATEAU_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(PLATEAU_CLANG_FORMAT)
  add_test(NAME style.clang_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
  set_tests_properties(style.clang_format PROPERTIES LABELS style ENVIRONMENT "CLANG_FORMAT=${PLATEAU_CLANG_FORMAT}")
endif()
