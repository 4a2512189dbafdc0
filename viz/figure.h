// Plateau viz — figures (colour strips, line and scatter charts, histograms) drawn with VTK's
// 2D context and charts, rendered offscreen and written as PNG (io::write_png).
//
// Every plot Plateau makes goes through this one path: the interference colour chart, the
// ΔE00-against-thickness and time-against-error (Pareto) charts of the studies, the panels of
// `plateau view`. The header carries no VTK types.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace plateau::viz {

/// sRGB-encoded 8-bit colour (already through the display transform).
struct Rgb8 {
    std::uint8_t r = 0, g = 0, b = 0;
};

/// Horizontal colour strips sharing one x axis (e.g. film thickness): one labelled row each.
struct StripPanel {
    struct Strip {
        std::string label;
        std::vector<Rgb8> colours;  ///< evenly spaced samples from x_min to x_max
    };
    std::string title, x_label, note;
    double x_min = 0, x_max = 1;
    std::vector<Strip> strips;
};

/// A series of an XY chart.
struct Series {
    enum class Style { Line, Points, Bars };
    std::string label;
    std::vector<double> x, y;
    Style style = Style::Line;
    std::optional<std::array<double, 3>> colour;  ///< RGB in [0, 1]; default: palette
    float width = 2.0f;                           ///< line width, or marker size for Points
    /// Line pattern (Line series) and marker shape (Points series), so that more series than
    /// palette colours stay distinguishable (see series_style()).
    enum class Dash { Solid, Dash, Dot, DashDot };
    enum class Marker { Circle, Square, Diamond, Cross, Plus };
    Dash dash = Dash::Solid;
    Marker marker = Marker::Circle;
};

/// A distinct (colour, dash, marker) for series i: the palette colour i mod 10, and dash and
/// marker advancing every 10 series.
void series_style(size_t index, Series& series);

/// An XY chart (VTK vtkChartXY).
struct XYPanel {
    std::string title, x_label, y_label;
    bool log_x = false, log_y = false;
    std::optional<std::pair<double, double>> x_range, y_range;
    /// `notes` go in the chart's top-right corner instead of the top-left (e.g. a histogram
    /// whose tall bars are on the left).
    bool notes_top_right = false;
    std::vector<Series> series;
    std::vector<std::string> notes;  ///< lines of text drawn in the chart's top-left corner
    bool legend = true;
    enum class Corner { TopRight, TopLeft, BottomRight, BottomLeft };
    Corner legend_corner = Corner::TopRight;  ///< where the legend sits inside the plot area
    bool legend_outside = false;              ///< legend to the right of the plot area instead
};

using Panel = std::variant<StripPanel, XYPanel>;

/// Panels stacked top to bottom; `weights` give their relative heights (default equal).
struct Figure {
    std::string title;
    int width = 1400, height = 900;
    std::vector<Panel> panels;
    std::vector<double> weights;
    /// Text sizes of the charts (XYPanel) are in pixels at 1: a small figure scales them down.
    double font_scale = 1;
};

/// An RGB image, rows top to bottom.
struct RgbImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> pixels;
};

/// Renders the figure offscreen (starting Xvfb if there is no display).
RgbImage render_figure(const Figure& figure);
/// Renders and writes a PNG through io::write_png (temporary file, then rename).
void save_figure_png(const Figure& figure, const std::string& path);

/// Nice tick positions covering [lo, hi] (about `target` of them).
std::vector<double> nice_ticks(double lo, double hi, int target = 8);

/// The default series palette (Tableau 10), RGB in [0, 1].
std::array<double, 3> palette_colour(size_t index);

}  // namespace plateau::viz
