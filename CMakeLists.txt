# Plateau: soap-film colour, thin-film interference and spectral sampling studies.
cmake_minimum_required(VERSION 3.25)

# C is enabled on purpose: VTK's export set defines VTK::mpi, which links MPI::MPI_C
# (see docs/design.md, toolchain). With CXX alone the generate step fails.
project(Plateau VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Soap-film colour: thin-film interference and spectral sampling studies")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(PLATEAU_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PLATEAU_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PLATEAU_BUILD_NOTEBOOKS "Build the literate C++ notebooks" ON)
option(PLATEAU_WARNINGS_AS_ERRORS "Treat project warnings as errors" ON)
option(PLATEAU_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
set(PLATEAU_SANITIZE "" CACHE STRING "Sanitizers for every project target, e.g. 'address,undefined'")
set(PLATEAU_ARCH "auto" CACHE STRING
    "Target ISA: 'auto' (x86-64-v3 when this CPU has AVX2+FMA), 'native', 'baseline', or a -march value")

include(cmake/PlateauDependencies.cmake)
include(cmake/PlateauCompileOptions.cmake)
include(cmake/PlateauModules.cmake)

# Data shipped with the repository (CIE tables, the Surface Evolver example).
set(PLATEAU_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_subdirectory(core)
add_subdirectory(viz)
add_subdirectory(studies)

if(PLATEAU_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
if(PLATEAU_BUILD_NOTEBOOKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/notebooks_cpp/CMakeLists.txt)
  add_subdirectory(notebooks_cpp)
endif()
