// Plateau viz — line drawings in 3D (or flat in the plane): tubes along polylines over
// translucent filled polygons, lit, rendered offscreen with VTK and supersampled. Used for the
// paper's Fig. 2 (`plateau figures`). The header carries no VTK types.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "figure.h"

namespace plateau::viz {

struct LineDrawing {
    using Point = std::array<double, 3>;
    using Colour = std::array<double, 3>;  ///< RGB in [0, 1], sRGB-encoded
    struct Polyline {
        std::vector<Point> points;
        Colour colour{0.1, 0.1, 0.12};
        double radius = 0.01;  ///< tube radius in scene units
    };
    /// A surface patch as triangles (points, and indices three by three).
    struct Patch {
        std::vector<Point> points;
        std::vector<std::array<int, 3>> triangles;
        Colour colour{0.8, 0.8, 0.8};
        double opacity = 1.0;
        bool lit = true;  ///< false: flat colour (drawings in the plane)
    };
    struct Marker {
        Point centre{0, 0, 0};
        double radius = 0.02;
        Colour colour{0.8, 0.1, 0.1};
    };
    int width = 1000, height = 1000;
    int supersample = 3;  ///< rendered at this multiple of the size and box-filtered down
    Colour background{1, 1, 1};
    std::vector<Polyline> lines;
    std::vector<Patch> patches;
    std::vector<Marker> markers;
    /// Camera: perspective with a vertical view angle, or parallel (orthographic) with the
    /// half-height `parallel_scale` in scene units.
    Point camera_position{0, 0, 5}, focal_point{0, 0, 0}, view_up{0, 1, 0};
    double view_angle_deg = 30;
    bool parallel = false;
    double parallel_scale = 1;
    std::string caption;  ///< drawn at the bottom of the picture ("" = none)
    int caption_font_px = 22;
};

/// Renders the drawing offscreen (starting Xvfb if there is no display).
RgbImage render_line_drawing(const LineDrawing& drawing);

}  // namespace plateau::viz
