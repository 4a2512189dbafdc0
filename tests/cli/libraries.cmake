# A command loads only the libraries it uses (docs/design.md §8.1). The executable and
# libplateau_core.so need none of VTK, X11, OpenImageIO, OpenColorIO, OpenEXR, libpng, Embree or
# MPI (their DT_NEEDED entries, read with readelf -d); each command is run with
# PLATEAU_REPORT_LIBRARIES and the objects it actually mapped are checked: the core commands map
# none of them, image writing maps OpenEXR/libpng/OCIO but neither OIIO nor VTK, only a chart PNG
# maps VTK and X11, and only mpirun maps MPI. The REQUIRE lists show each check can fail.
set(_heavy "vtk" "libX11" "OpenImageIO" "OpenColorIO" "OpenEXR" "libpng" "embree" "libmpi" "open-pal" "open-rte")
list(JOIN _heavy "@@" _heavy_all)
set(_libwork ${PLATEAU_CLI_WORK}/libraries)

find_program(PLATEAU_READELF NAMES readelf)
if(PLATEAU_READELF)
  add_test(NAME libraries.needed_by_executable_and_core COMMAND ${CMAKE_COMMAND}
    -DREADELF=${PLATEAU_READELF} "-DFILES=$<TARGET_FILE:plateau>@@$<TARGET_FILE:plateau_core>"
    "-DFORBID=${_heavy_all}" -P ${CMAKE_CURRENT_SOURCE_DIR}/needed_check.cmake)
  set_tests_properties(libraries.needed_by_executable_and_core PROPERTIES LABELS "cli;libraries")
  # The check itself: the viz module does need VTK.
  add_test(NAME libraries.needed_check_sees_vtk COMMAND ${CMAKE_COMMAND}
    -DREADELF=${PLATEAU_READELF} "-DFILES=$<TARGET_FILE:plateau_module_viz>" "-DFORBID=vtk"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/needed_check.cmake)
  set_tests_properties(libraries.needed_check_sees_vtk PROPERTIES WILL_FAIL TRUE LABELS "cli;libraries")
endif()

# plateau_libraries_test(<name> [FORBID regex...] [REQUIRE regex...] [LAUNCH cmd...] ARGS args...)
function(plateau_libraries_test name)
  cmake_parse_arguments(T "" "" "FORBID;REQUIRE;LAUNCH;ARGS;ENVIRONMENT" ${ARGN})
  list(JOIN T_ARGS "@@" cmd)
  list(JOIN T_FORBID "@@" forbid)
  list(JOIN T_REQUIRE "@@" require)
  list(JOIN T_LAUNCH "@@" launch)
  add_test(NAME libraries.${name} COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:plateau>@@${cmd}"
    -DWORKDIR=${_libwork}/${name} "-DFORBID=${forbid}" "-DREQUIRE=${require}" "-DLAUNCH=${launch}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/libraries_check.cmake)
  set_tests_properties(libraries.${name} PROPERTIES LABELS "cli;libraries")
  if(T_ENVIRONMENT)
    set_tests_properties(libraries.${name} PROPERTIES ENVIRONMENT "${T_ENVIRONMENT}")
  endif()
endfunction()

plateau_libraries_test(version FORBID ${_heavy} REQUIRE "libplateau_core" ARGS --version)
plateau_libraries_test(help FORBID ${_heavy} ARGS --help)
plateau_libraries_test(film FORBID ${_heavy} ARGS film --thickness 250 --angle 30 --wavelength 550 --ior water)
plateau_libraries_test(color_delta_e FORBID ${_heavy}
  ARGS color delta-e --lab1 50,2.6772,-79.7751 --lab2 50,0,-82.7485)
plateau_libraries_test(schemes FORBID ${_heavy} ARGS schemes)
plateau_libraries_test(chart_csv FORBID ${_heavy} ARGS chart --thickness 0:1500:5 --csv c.csv)
plateau_libraries_test(cluster_info FORBID ${_heavy} ARGS cluster info 120cell)
plateau_libraries_test(study_sampling_csv FORBID ${_heavy}
  ARGS study sampling --schemes rgb2,uniform41 --thickness 0:500:50 --angles 0 --repeats 1 --csv s.csv)
# Writing images maps the image writers, never OpenImageIO, VTK or MPI.
plateau_libraries_test(render FORBID vtk libX11 OpenImageIO libmpi REQUIRE OpenEXR libpng OpenColorIO embree
  ARGS render --preset hypercube --size 320x180 --quiet --out .)
plateau_libraries_test(chart_exr FORBID vtk libX11 OpenImageIO libmpi embree REQUIRE OpenEXR
  ARGS chart --thickness 0:1500:5 --exr c.exr)
# Only a figure maps VTK (and X11). Debian's VTK links libmpi (vtkInteractionStyle and
# vtkInfovisCore need vtkFiltersExtraction -> vtkParallelDIY -> vtkParallelMPI), so a figure maps
# libmpi too, but MPI is never initialised: Plateau's MPI module stays unloaded.
plateau_libraries_test(chart_png FORBID OpenImageIO plateau_mpi embree REQUIRE vtkRenderingCore libX11
  ARGS chart --thickness 0:1500:5 --png c.png)
# Only an MPI launcher maps MPI.
if(PLATEAU_WITH_MPI AND PLATEAU_MPIEXEC)
  plateau_libraries_test(render_under_mpirun FORBID vtk libX11 OpenImageIO REQUIRE libmpi
    LAUNCH ${PLATEAU_MPIEXEC} -np 1
    # HWLOC_COMPONENTS=-gl: no X display probing by mpirun (tests/cli/mpi.cmake).
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;HWLOC_COMPONENTS=-gl"
    ARGS render --preset hypercube --size 320x180 --quiet --set output.png= --out .)
  # The slow unwinder under LeakSanitizer, as for the MPI tests (mpi.cmake).
  set_property(TEST libraries.render_under_mpirun APPEND PROPERTY ENVIRONMENT_MODIFICATION
               "ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0")
endif()
