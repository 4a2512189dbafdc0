# core/: the Plateau library. No VTK, no command-line code (docs/design.md §8).

# The CIE tables are compiled in from data/cie/*.csv by cmake/EmbedTables.cmake.
set(_cie_csvs
  ${PLATEAU_DATA_DIR}/cie/cie1931_2deg_1nm.csv ${PLATEAU_DATA_DIR}/cie/cie1964_10deg_1nm.csv
  ${PLATEAU_DATA_DIR}/cie/cie_d65_1nm.csv ${PLATEAU_DATA_DIR}/cie/cie_a_1nm.csv)
set(_cie_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/cie_data.cpp)
add_custom_command(OUTPUT ${_cie_cpp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -DDATA_DIR=${PLATEAU_DATA_DIR}/cie -DOUT=${_cie_cpp} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedTables.cmake
  DEPENDS ${_cie_csvs} ${PROJECT_SOURCE_DIR}/cmake/EmbedTables.cmake
  COMMENT "Embedding CIE tables from data/cie")

# The preset scenes are compiled in from data/scenes/*.json by cmake/EmbedPresets.cmake.
file(GLOB _preset_jsons CONFIGURE_DEPENDS ${PLATEAU_DATA_DIR}/scenes/*.json)
set(_presets_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/presets.cpp)
add_custom_command(OUTPUT ${_presets_cpp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -DSCENES_DIR=${PLATEAU_DATA_DIR}/scenes -DOUT=${_presets_cpp} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  DEPENDS ${_preset_jsons} ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  COMMENT "Embedding preset scenes from data/scenes")

# The shipped designed node sets are compiled in from data/designed/*.json by cmake/EmbedDesigned.cmake.
file(GLOB _designed_jsons CONFIGURE_DEPENDS ${PLATEAU_DATA_DIR}/designed/*.json)
set(_designed_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/designed_sets.cpp)
add_custom_command(OUTPUT ${_designed_cpp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -DDESIGNED_DIR=${PLATEAU_DATA_DIR}/designed -DOUT=${_designed_cpp} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedDesigned.cmake
  DEPENDS ${_designed_jsons} ${PROJECT_SOURCE_DIR}/cmake/EmbedDesigned.cmake
  COMMENT "Embedding designed node sets from data/designed")

# generated/common/version.h: the version and the sources' git describe, checked at every build
# (cmake/GitDescribe.cmake rewrites the header only when the describe changes).
find_package(Git QUIET)
set(_version_h ${CMAKE_CURRENT_BINARY_DIR}/generated/common/version.h)
add_custom_target(plateau_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} "-DGIT_EXECUTABLE=${GIT_EXECUTABLE}"
    -DPROJECT_VERSION=${PROJECT_VERSION} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/common/version.h.in -DOUT=${_version_h}
    -P ${PROJECT_SOURCE_DIR}/cmake/GitDescribe.cmake
  BYPRODUCTS ${_version_h}
  COMMENT "Checking the sources' git describe for common/version.h")

# libplateau_core.so: everything that needs no heavy library (docs/design.md §8.1). Image files
# and colour management (OpenEXR, libpng, OCIO, OIIO) and ray tracing (Embree) are in modules,
# loaded when first used; keep OIIO, OCIO, OpenEXR, Embree, VTK and MPI out of this list.
add_library(plateau_core SHARED
  common/error.cpp
  common/limits.cpp
  common/parse.cpp
  common/json_reader.cpp
  common/statistics.cpp
  common/thread_limit.cpp
  common/module.cpp
  optics/ior.cpp
  optics/stress.cpp
  optics/film_table.cpp
  colour/cie.cpp
  colour/colorimetry.cpp
  colour/delta_e.cpp
  spectral/film_kernel.cpp
  spectral/film_stack.cpp
  spectral/path_schemes.cpp
  spectral/scheme_registry.cpp
  spectral/per_film_schemes.cpp
  spectral/adaptive.cpp
  spectral/designed.cpp
  spectral/designer.cpp
  spectral/design_study.cpp
  ${_designed_cpp}
  spectral/chart.cpp
  spectral/study.cpp
  spectral/table_cache.cpp
  io/atomic_file.cpp
  io/image_io.cpp
  io/ocio.cpp
  io/display_colour.cpp
  render/environment.cpp
  render/camera.cpp
  render/stereo.cpp
  render/pixel_samples.cpp
  render/progress.cpp
  render/ray_tracer.cpp
  render/cluster_tracer.cpp
  render/aov.cpp
  render/renderer.cpp
  render/output.cpp
  render/scene_file.cpp
  render/scene_build.cpp
  render/image_study.cpp
  render/vertex_colours.cpp
  render/auto_scheme.cpp
  ${_presets_cpp}
  geometry/types.cpp
  geometry/vec4.cpp
  geometry/bvh.cpp
  geometry/sectors.cpp
  geometry/cluster.cpp
  geometry/polytope.cpp
  geometry/planar_cluster.cpp
  geometry/bubbles.cpp
  geometry/mesh_cluster.cpp
  geometry/mesh_io.cpp
  geometry/evolver_io.cpp
  geometry/evolver_run.cpp
  geometry/mesh_formats.cpp
  geometry/cluster_factory.cpp
  thickness/gradient_noise.cpp
  thickness/thickness_field.cpp
  thickness/drainage.cpp
  ${_cie_cpp}
)
add_dependencies(plateau_core plateau_version)
target_include_directories(plateau_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(plateau_core
  # oneTBB is public: programs and tests built on core use it too (libplateau_core needs it anyway).
  PUBLIC Imath::Imath nlohmann_json::nlohmann_json TBB::tbb
  PRIVATE plateau_compile_options Threads::Threads NLopt::nlopt Eigen3::Eigen ${CMAKE_DL_LIBS})
set_target_properties(plateau_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# Calls inside the library bind inside it (no interposition through the PLT).
target_compile_options(plateau_core PRIVATE -fno-semantic-interposition)

# The modules of core (common/module.h).
plateau_add_module(image io/image_module.cpp io/ocio_module.cpp)
target_link_libraries(plateau_module_image PRIVATE OpenEXR::OpenEXR PNG::PNG OpenColorIO::OpenColorIO TBB::tbb)
plateau_add_module(oiio io/oiio_module.cpp)
target_link_libraries(plateau_module_oiio PRIVATE OpenImageIO::OpenImageIO)
plateau_add_module(embree render/embree_module.cpp)
target_link_libraries(plateau_module_embree PRIVATE embree)

# plateau::core — the library and its modules (built with it, loaded when used).
add_library(plateau_core_with_modules INTERFACE)
target_link_libraries(plateau_core_with_modules INTERFACE plateau_core)
add_dependencies(plateau_core_with_modules plateau_modules)
add_library(plateau::core ALIAS plateau_core_with_modules)
target_compile_definitions(plateau_core PUBLIC PLATEAU_DATA_DIR="${PLATEAU_DATA_DIR}")

# The batched film kernel: sqrt without errno and no FP-trap semantics let g++ if-convert and
# vectorise its loops. Neither flag allows reassociation, so the compensated (double-double)
# phase arithmetic stays exact.
set_source_files_properties(spectral/film_kernel.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
