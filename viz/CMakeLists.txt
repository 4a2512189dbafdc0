# viz/: the VTK front end — figures (every chart Plateau plots) and the 3D viewer.
find_package(X11 REQUIRED)

# The "viz" module: VTK and X11, loaded when a command first draws, writes a VTP or opens a view.
plateau_add_module(viz
  display.cpp
  figure.cpp
  line_drawing.cpp
  vtp_writer.cpp
  viewer.cpp
  view_pipeline.cpp
  view_recolour.cpp
  view_export.cpp
  viz_module.cpp
)
target_include_directories(plateau_module_viz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plateau_module_viz PRIVATE ${VTK_LIBRARIES} X11::X11)
# Without autoinit, vtkRenderWindow::New() returns the abstract class (docs/design.md §9.1).
vtk_module_autoinit(TARGETS plateau_module_viz MODULES ${VTK_LIBRARIES})

# plateau::viz — the functions of viz/*.h for the program, calling into the module.
add_library(plateau_viz STATIC viz_facade.cpp)
add_library(plateau::viz ALIAS plateau_viz)
target_include_directories(plateau_viz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plateau_viz PUBLIC plateau::core PRIVATE plateau_compile_options)
