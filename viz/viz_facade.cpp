// Plateau viz — the functions of figure.h, display.h, line_drawing.h, vtp_writer.h and viewer.h as the program
// sees them: each loads the "viz" module (VTK, X11) on first use and calls its implementation
// (viz/viz_module.h). A command that draws nothing never maps VTK.
#include "common/module.h"
#include "viz_module.h"

namespace plateau::viz {

namespace {
const VizModule& module() { return modules::table<VizModule>("viz"); }
}  // namespace

void series_style(size_t index, Series& series) { module().series_style(index, series); }
RgbImage render_figure(const Figure& figure) { return module().render_figure(figure); }
void save_figure_png(const Figure& figure, const std::string& path) { module().save_figure_png(figure, path); }
std::vector<double> nice_ticks(double lo, double hi, int target) { return module().nice_ticks(lo, hi, target); }
std::array<double, 3> palette_colour(size_t index) { return module().palette_colour(index); }
void ensure_display() { module().ensure_display(); }
bool has_user_display() { return module().has_user_display(); }

void write_vtp(const std::string& path, const geometry::TriangleMesh& mesh, const std::vector<double>* thickness_nm,
               const VtpOptions& options) {
    module().write_vtp(path, mesh, thickness_nm, options);
}

ViewerReport run_viewer(const ViewerSource& source, render::VertexColouring& colouring,
                        const ViewerSettings& settings) {
    return module().run_viewer(source, colouring, settings);
}

double view_auto_exposure(const render::ThicknessMesh& mesh, render::VertexColouring& colouring) {
    return module().view_auto_exposure(mesh, colouring);
}

std::vector<std::string> viewer_key_help(const ViewerSource& source) { return module().viewer_key_help(source); }

void export_view_vtp(const std::string& path, const render::ThicknessMesh& mesh,
                     const render::VertexColouring& colouring, double exposure_stops,
                     const std::vector<std::pair<std::string, std::string>>& metadata) {
    module().export_view_vtp(path, mesh, colouring, exposure_stops, metadata);
}

std::string scheme_array_suffix(const std::string& spec) { return module().scheme_array_suffix(spec); }

RgbImage render_line_drawing(const LineDrawing& drawing) { return module().render_line_drawing(drawing); }

}  // namespace plateau::viz
