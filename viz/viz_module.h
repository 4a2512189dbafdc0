// Plateau viz — the table of the "viz" module (common/module.h): everything in viz/ that needs
// VTK or X11, loaded when a command first draws a figure, writes a VTP file or opens a view.
// The functions of figure.h, display.h, vtp_writer.h and viewer.h call through it
// (viz/viz_facade.cpp); the module (viz/viz_module.cpp) holds their VTK implementations.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "display.h"
#include "figure.h"
#include "line_drawing.h"
#include "viewer.h"
#include "vtp_writer.h"

namespace plateau::viz {

struct VizModule {
    static constexpr std::uint32_t kAbi = 2;
    void (*series_style)(size_t index, Series& series);
    RgbImage (*render_figure)(const Figure& figure);
    void (*save_figure_png)(const Figure& figure, const std::string& path);
    std::vector<double> (*nice_ticks)(double lo, double hi, int target);
    std::array<double, 3> (*palette_colour)(size_t index);
    void (*ensure_display)();
    bool (*has_user_display)();
    void (*write_vtp)(const std::string& path, const geometry::TriangleMesh& mesh,
                      const std::vector<double>* thickness_nm, const VtpOptions& options);
    ViewerReport (*run_viewer)(const ViewerSource& source, render::VertexColouring& colouring,
                               const ViewerSettings& settings);
    double (*view_auto_exposure)(const render::ThicknessMesh& mesh, render::VertexColouring& colouring);
    std::vector<std::string> (*viewer_key_help)(const ViewerSource& source);
    void (*export_view_vtp)(const std::string& path, const render::ThicknessMesh& mesh,
                            const render::VertexColouring& colouring, double exposure_stops,
                            const std::vector<std::pair<std::string, std::string>>& metadata);
    std::string (*scheme_array_suffix)(const std::string& spec);
    RgbImage (*render_line_drawing)(const LineDrawing& drawing);
};

}  // namespace plateau::viz
