// Plateau viz — the entry point of the "viz" module (viz/viz_module.h). The module is linked
// with a version script that keeps every other symbol local, so the functions named here are
// the module's own VTK implementations, never the facades of the program that loads it.
#include "viz_module.h"

#include "common/module.h"

namespace plateau::viz {
namespace {
const VizModule kTable = {
    &series_style,    &render_figure,    &save_figure_png,     &nice_ticks,          &palette_colour,
    &ensure_display,  &has_user_display, &write_vtp,           &run_viewer,          &view_auto_exposure,
    &viewer_key_help, &export_view_vtp,  &scheme_array_suffix, &render_line_drawing,
};
}  // namespace
}  // namespace plateau::viz

PLATEAU_MODULE_EXPORT(viz, plateau::viz::VizModule, plateau::viz::kTable)
