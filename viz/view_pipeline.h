// Plateau viz — the VTK pipeline of `plateau view`: the window, one renderer per panel
// (viz/view_layout.h), the four 3D views sharing one camera and one mesh with their own per-vertex
// arrays, scalar bars, titles and notes, the chart panel, the status bar and the help overlay.
// It knows how to show things, not what to show: the viewer (viewer.cpp) fills it. Internal to viz/.
#pragma once

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkContextActor.h>
#include <vtkFeatureEdges.h>
#include <vtkFloatArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkUnsignedCharArray.h>

#include <array>
#include <string>
#include <vector>

#include "figure.h"
#include "view_layout.h"
#include "viewer.h"

namespace plateau::viz {

/// A range [lo, hi] widened to multiples of a nice step (1, 2, 2.5, 5 × 10^k) giving 4–6 labels.
struct NiceRange {
    double lo, hi;
    int labels;
};
NiceRange nice_range(double lo, double hi);
/// The smallest of 1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10^k at or above v (1 for v ≤ 0).
double nice_ceiling(double v);
/// snprintf of one number.
std::string fmt(const char* format, double v);

struct ViewPipeline {
    /// Creates every actor and puts it in its panel; text sizes scale with the window
    /// (1200 × 700 = 1).
    void build(int width, int height, bool offscreen);
    /// Puts a mesh into the four views (points and triangles shared, one scalar array each), the
    /// thickness into view 1 with a nice range on its bar, and sizes the colour and ΔE00 arrays.
    void set_mesh(const render::ThicknessMesh& mesh);
    /// Copies display colours (3 bytes per vertex) and ΔE00 values into the views' arrays.
    void set_reference_colours(const std::vector<std::uint8_t>& rgb);
    void set_scheme_colours(const std::vector<std::uint8_t>& rgb, const std::vector<float>& dE);
    /// The ΔE00 colour range [0, hi] of view 4 and the number of labels on its bar.
    void set_dE_range(double hi, int labels);
    /// Replaces the chart panel's content by a figure.
    void set_chart(const Figure& fig);
    /// Centres the help block horizontally in the window and shows or hides it.
    void set_help(const std::string& text, bool visible);
    void set_opacity(double opacity);
    void set_camera(const ViewerCamera& c);
    Imath::V3d eye() const;
    /// Pixel size of the chart panel in the current window.
    std::pair<int, int> chart_size();
    void render();
    int font(int px) const;

    double font_scale = 1;
    /// The charts' text scale: as font_scale, but down to half size (their text is denser).
    double chart_font_scale = 1;
    vtkNew<vtkRenderWindow> window;
    std::array<vtkNew<vtkRenderer>, kViewPanelCount> ren;
    vtkNew<vtkCamera> camera;
    std::array<vtkNew<vtkPolyData>, 4> poly;  ///< one per view: shared points and cells, own scalars
    vtkNew<vtkFloatArray> thickness;
    vtkNew<vtkUnsignedCharArray> rgb_full, rgb_scheme;
    vtkNew<vtkFloatArray> dE;
    vtkNew<vtkFeatureEdges> edges;
    std::array<vtkNew<vtkPolyDataMapper>, 4> mapper;
    std::array<vtkNew<vtkActor>, 4> actor;
    std::array<vtkNew<vtkActor>, 4> edge_actor;
    vtkNew<vtkPolyDataMapper> edge_mapper;
    vtkNew<vtkLookupTable> lut_thickness, lut_dE;
    vtkNew<vtkScalarBarActor> bar_thickness, bar_dE;
    std::array<vtkNew<vtkTextActor>, 4> title, note;
    vtkNew<vtkTextActor> status, help_text;
    vtkNew<vtkRenderer> overlay;
    vtkNew<vtkContextActor> chart;
    std::vector<vtkSmartPointer<vtkObject>> chart_keep;
};

}  // namespace plateau::viz
