# Finds every third-party library Plateau uses and repairs the known packaging faults of the
# Debian 12 packages (docs/design.md §9.1), so that users never have to.

# --- OpenImageIO: its imported target lists /usr/include/opencv4, which exists only when
#     libopencv-dev is installed. Drop that include directory.
find_package(OpenImageIO CONFIG REQUIRED)
foreach(_tgt OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  if(TARGET ${_tgt})
    get_target_property(_inc ${_tgt} INTERFACE_INCLUDE_DIRECTORIES)
    if(_inc)
      list(FILTER _inc EXCLUDE REGEX "opencv4")
      set_target_properties(${_tgt} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_inc}")
    endif()
  endif()
endforeach()

# --- OpenColorIO: Debian installs OpenColorIOConfig.cmake directly in /usr/share/cmake and the
#     prefix it computes is "/", so the target's include dir would be "/include". pkg-config
#     gives a correct imported target; wrap it under the usual name.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLATEAU_OCIO REQUIRED IMPORTED_TARGET OpenColorIO)
if(NOT TARGET OpenColorIO::OpenColorIO)
  add_library(OpenColorIO::OpenColorIO INTERFACE IMPORTED)
  target_link_libraries(OpenColorIO::OpenColorIO INTERFACE PkgConfig::PLATEAU_OCIO)
endif()

find_package(Imath CONFIG REQUIRED)     # prints a harmless note about PyImath; not fatal
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)            # PNG files are written through libpng (docs/design.md §8.1)
find_package(TBB CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)  # imported target is plain `embree`
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(NLopt CONFIG REQUIRED)   # the node-set designer (core/spectral/designer.cpp)
find_package(Eigen3 CONFIG REQUIRED)  # its small dense linear algebra

# --- VTK: the front end (viz/) and every chart. vtk_module_autoinit is called per target in
#     viz/CMakeLists.txt; without it vtkRenderWindow::New() returns the abstract class.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonColor CommonTransforms
  FiltersSources FiltersCore FiltersGeneral FiltersGeometry
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
  RenderingContext2D RenderingContextOpenGL2
  InteractionStyle ChartsCore ViewsContext2D IOXML IOImage)

if(PLATEAU_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(PLATEAU_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
endif()

find_program(PLATEAU_XVFB_EXECUTABLE Xvfb)
