# studies/: the `plateau` program — one folder per subcommand (study programs, charts,
# renders, stress tests), sharing cli/.
add_library(plateau_cli STATIC
  cli/options.cpp
  film/film_command.cpp
  color/color_command.cpp
  chart/chart_command.cpp
  render/render_command.cpp
  render/distributed.cpp
  cli/mpi_session.cpp
  images/images_command.cpp
  schemes/schemes_command.cpp
  design/design_command.cpp
  sampling/study_command.cpp
  sampling/sampling_command.cpp
  stress/stress_command.cpp
  cluster/cluster_options.cpp
  cluster/cluster_command.cpp
  cluster/cluster_info.cpp
  cluster/evolve_command.cpp
  thickness/thickness_command.cpp
  view/view_command.cpp
  figures/figures_command.cpp
)
target_include_directories(plateau_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# MPI (optional, on when found): `mpirun -np K plateau render|study ...` splits the work.
find_package(MPI COMPONENTS C QUIET)
option(PLATEAU_WITH_MPI "Build plateau with MPI support (mpirun -np K plateau ...)" ${MPI_C_FOUND})
if(PLATEAU_WITH_MPI)
  find_package(MPI COMPONENTS C REQUIRED)
  # The "mpi" module: loaded only when an MPI launcher started the process (cli/mpi_session.h).
  plateau_add_module(mpi cli/mpi_module.cpp)
  target_include_directories(plateau_module_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(plateau_module_mpi PRIVATE MPI::MPI_C)
  target_compile_definitions(plateau_cli PUBLIC PLATEAU_HAVE_MPI=1)
  find_program(PLATEAU_MPIEXEC NAMES mpirun mpiexec)
endif()
message(STATUS "Plateau: MPI ${PLATEAU_WITH_MPI}")
target_link_libraries(plateau_cli PUBLIC plateau::core plateau::viz CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE plateau_compile_options)

add_executable(plateau cli/main.cpp)
target_link_libraries(plateau PRIVATE plateau_cli plateau_compile_options)

if(PLATEAU_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
