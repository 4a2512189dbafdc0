#include "view_pipeline.h"

#include <vtkCellArray.h>
#include <vtkContextScene.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkProperty.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "figure_scene.h"
#include "render/image_study.h"

namespace plateau::viz {

double nice_ceiling(double v) {
    if (!(v > 0)) return 1;
    const double mag = std::pow(10.0, std::floor(std::log10(v)));
    for (double m : {1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0})
        if (m * mag >= v * (1 - 1e-12)) return m * mag;
    return 10 * mag;
}

NiceRange nice_range(double lo, double hi) {
    if (!(hi > lo)) hi = lo + 1;
    const double raw = (hi - lo) / 4;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = 10 * mag;
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (m * mag >= raw * (1 - 1e-9)) {
            step = m * mag;
            break;
        }
    const double a = std::floor(lo / step + 1e-9) * step, b = std::ceil(hi / step - 1e-9) * step;
    return {a, b, static_cast<int>(std::lround((b - a) / step)) + 1};
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

namespace {

constexpr double kBackground[3] = {0.30, 0.31, 0.33};

void style_text(vtkTextProperty* t, int size, bool bold, double r = 0.96, double g = 0.96, double b = 0.96) {
    t->SetFontFamilyToArial();
    t->SetFontSize(size);
    t->SetBold(bold);
    t->SetColor(r, g, b);
    t->SetShadow(false);
}

void place(vtkTextActor* a, double x, double y, bool top, bool right = false) {
    a->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    a->SetPosition(x, y);
    a->GetTextProperty()->SetVerticalJustification(top ? VTK_TEXT_TOP : VTK_TEXT_BOTTOM);
    a->GetTextProperty()->SetJustification(right ? VTK_TEXT_RIGHT : VTK_TEXT_LEFT);
}

/// A 256-entry lookup table through RGB control points (evenly spaced).
void ramp(vtkLookupTable* lut, const std::vector<std::array<double, 3>>& stops) {
    lut->SetNumberOfTableValues(256);
    for (int i = 0; i < 256; ++i) {
        const double t = i / 255.0 * static_cast<double>(stops.size() - 1);
        const size_t k = std::min(stops.size() - 2, static_cast<size_t>(t));
        const double f = t - static_cast<double>(k);
        double c[3];
        for (int j = 0; j < 3; ++j) c[j] = (1 - f) * stops[k][j] + f * stops[k + 1][j];
        lut->SetTableValue(i, c[0], c[1], c[2], 1.0);
    }
    lut->SetRampToLinear();
    lut->Build();
}

void style_bar(vtkScalarBarActor* bar, vtkLookupTable* lut, const char* title, double font_scale) {
    bar->SetLookupTable(lut);
    bar->SetTitle(title);
    bar->SetNumberOfLabels(5);
    bar->SetLabelFormat("%-.4g");
    bar->SetOrientationToVertical();
    bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    bar->SetPosition(0.845, 0.14);
    bar->SetWidth(0.145);
    bar->SetHeight(0.70);
    bar->SetBarRatio(0.3);
    bar->UnconstrainedFontSizeOn();
    bar->SetTextPositionToPrecedeScalarBar();
    style_text(bar->GetTitleTextProperty(), static_cast<int>(std::lround(13 * font_scale)), true);
    style_text(bar->GetLabelTextProperty(), static_cast<int>(std::lround(12 * font_scale)), false);
    bar->GetTitleTextProperty()->SetItalic(false);
    bar->GetLabelTextProperty()->SetItalic(false);
    bar->SetVerticalTitleSeparation(6);
}

}  // namespace

void ViewPipeline::build(int width, int height, bool offscreen) {
    // Text sizes are in pixels: scale them with the window (1200 x 700 = 1).
    const double scale = std::min(width / 1200.0, height / 700.0);
    font_scale = std::clamp(scale, 0.75, 2.0);
    chart_font_scale = std::clamp(scale, 0.5, 2.0);
    window->SetSize(width, height);
    window->SetOffScreenRendering(offscreen ? 1 : 0);
    window->SetMultiSamples(0);
    window->SetAlphaBitPlanes(1);
    window->SetWindowName("plateau view");
    const auto layout = view_layout();
    for (int i = 0; i < kViewPanelCount; ++i) {
        auto& r = ren[static_cast<size_t>(i)];
        r->SetViewport(layout[i].x0, layout[i].y0, layout[i].x1, layout[i].y1);
        window->AddRenderer(r);
    }
    for (int i = 0; i < 4; ++i) {
        auto& r = ren[static_cast<size_t>(i)];
        r->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
        r->SetActiveCamera(camera);
        r->SetUseDepthPeeling(1);
        r->SetMaximumNumberOfPeels(8);
        r->SetOcclusionRatio(0.05);
    }
    ren[kChartPanel]->SetBackground(1, 1, 1);
    ren[kChartPanel]->InteractiveOff();
    ren[kStatusPanel]->SetBackground(0.12, 0.12, 0.13);
    ren[kStatusPanel]->InteractiveOff();

    // One poly data with every per-vertex array; each mapper colours by its own array.
    thickness->SetName("thickness_nm");
    rgb_full->SetName("colour_full");
    rgb_full->SetNumberOfComponents(3);
    rgb_scheme->SetName("colour_scheme");
    rgb_scheme->SetNumberOfComponents(3);
    dE->SetName("dE00");

    ramp(lut_thickness, {{0.267, 0.005, 0.329},
                         {0.283, 0.141, 0.458},
                         {0.254, 0.265, 0.530},
                         {0.207, 0.372, 0.553},
                         {0.164, 0.471, 0.558},
                         {0.128, 0.567, 0.551},
                         {0.135, 0.659, 0.518},
                         {0.267, 0.749, 0.441},
                         {0.478, 0.821, 0.318},
                         {0.741, 0.873, 0.150},
                         {0.993, 0.906, 0.144}});  // viridis
    {
        // The heat ramp of `plateau study images` (render::heat_map_rgb), so ΔE maps look alike.
        std::vector<float> t(256);
        for (int i = 0; i < 256; ++i) t[static_cast<size_t>(i)] = static_cast<float>(i) / 255.0f;
        const auto px = render::heat_map_rgb(t, 1.0);
        lut_dE->SetNumberOfTableValues(256);
        for (int i = 0; i < 256; ++i)
            lut_dE->SetTableValue(i, px[3 * static_cast<size_t>(i)] / 255.0, px[3 * static_cast<size_t>(i) + 1] / 255.0,
                                  px[3 * static_cast<size_t>(i) + 2] / 255.0, 1.0);
    }

    for (size_t i = 0; i < 4; ++i) {
        auto& m = mapper[i];
        m->SetInputData(poly[i]);
        m->SetScalarModeToUsePointData();
        m->ScalarVisibilityOn();
        if (i == 0 || i == 3) {
            m->SetLookupTable(i == 0 ? lut_thickness.Get() : lut_dE.Get());
            m->UseLookupTableScalarRangeOn();
            m->SetColorModeToMapScalars();
            m->InterpolateScalarsBeforeMappingOn();  // the colour map is exact across each triangle
        } else {
            m->SetColorModeToDirectScalars();
        }
        auto& a = actor[i];
        a->SetMapper(m);
        // Unlit: what is shown is exactly the computed display colour.
        a->GetProperty()->LightingOff();
        a->GetProperty()->SetAmbient(1.0);
        a->GetProperty()->SetDiffuse(0.0);
        a->GetProperty()->SetSpecular(0.0);
        a->GetProperty()->BackfaceCullingOff();
        ren[i]->AddActor(a);

        // The Plateau borders (each film's boundary) as thin dark lines: the cluster's structure.
        edge_actor[i]->SetMapper(edge_mapper);
        edge_actor[i]->GetProperty()->SetColor(0.08, 0.08, 0.09);
        edge_actor[i]->GetProperty()->SetOpacity(0.55);
        edge_actor[i]->GetProperty()->SetLineWidth(1.0);
        edge_actor[i]->GetProperty()->LightingOff();
        ren[i]->AddActor(edge_actor[i]);

        style_text(title[i]->GetTextProperty(), font(15), true);
        place(title[i], 0.03, 0.975, true);
        ren[i]->AddActor2D(title[i]);
        style_text(note[i]->GetTextProperty(), font(12), false, 0.90, 0.90, 0.90);
        place(note[i], 0.03, 0.02, false);
        ren[i]->AddActor2D(note[i]);
    }
    edges->SetInputData(poly[0]);
    edges->BoundaryEdgesOn();
    edges->FeatureEdgesOff();
    edges->NonManifoldEdgesOff();
    edges->ManifoldEdgesOff();
    edges->ColoringOff();
    edge_mapper->SetInputConnection(edges->GetOutputPort());
    edge_mapper->ScalarVisibilityOff();

    style_bar(bar_thickness, lut_thickness, "nm", font_scale);
    ren[kThicknessPanel]->AddActor2D(bar_thickness);
    style_bar(bar_dE, lut_dE,
              "\xCE\x94"
              "E00",
              font_scale);
    ren[kDeltaEPanel]->AddActor2D(bar_dE);

    ren[kChartPanel]->AddActor(chart);
    style_text(help_text->GetTextProperty(), font(14), false, 0.05, 0.05, 0.05);
    help_text->GetTextProperty()->SetFontFamilyToCourier();
    help_text->GetTextProperty()->SetBackgroundColor(1.0, 0.98, 0.88);
    help_text->GetTextProperty()->SetBackgroundOpacity(0.96);
    help_text->GetTextProperty()->SetFrame(true);
    help_text->GetTextProperty()->SetFrameColor(0.3, 0.3, 0.3);
    // The help sits on an overlay layer over the whole window (layer 1 does not clear the image).
    window->SetNumberOfLayers(2);
    overlay->SetLayer(1);
    overlay->InteractiveOff();
    overlay->SetViewport(0, 0, 1, 1);
    window->AddRenderer(overlay);
    place(help_text, 0.25, 0.55, false);
    help_text->GetTextProperty()->SetVerticalJustificationToCentered();
    overlay->AddActor2D(help_text);

    style_text(status->GetTextProperty(), font(13), false, 0.92, 0.92, 0.92);
    place(status, 0.006, 0.5, false);
    status->GetTextProperty()->SetVerticalJustificationToCentered();
    ren[kStatusPanel]->AddActor2D(status);
}

void ViewPipeline::set_mesh(const render::ThicknessMesh& tm) {
    const auto& m = tm.mesh;
    const auto n = static_cast<vtkIdType>(m.positions.size());
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(n);
    for (vtkIdType i = 0; i < n; ++i) {
        const auto& p = m.positions[static_cast<size_t>(i)];
        points->SetPoint(i, p.x, p.y, p.z);
    }
    vtkNew<vtkCellArray> polys;
    polys->AllocateExact(static_cast<vtkIdType>(m.triangles.size()), static_cast<vtkIdType>(3 * m.triangles.size()));
    for (const auto& t : m.triangles) {
        const vtkIdType ids[3] = {t[0], t[1], t[2]};
        polys->InsertNextCell(3, ids);
    }
    for (auto& p : poly) {
        p->SetPoints(points);
        p->SetPolys(polys);
    }
    thickness->SetNumberOfValues(n);
    double lo = 1e300, hi = -1e300;
    for (vtkIdType i = 0; i < n; ++i) {
        const double d = tm.thickness_nm[static_cast<size_t>(i)];
        thickness->SetValue(i, static_cast<float>(d));
        lo = std::min(lo, d);
        hi = std::max(hi, d);
    }
    if (n == 0) lo = 0, hi = 1;
    // The colour scale ends at the 95th percentile (nearest rank), so that a few very thick
    // vertices (the liquid collecting at the bottom of a draining bubble) do not flatten the map.
    if (n > 0) {
        std::vector<double> sorted(tm.thickness_nm.begin(), tm.thickness_nm.begin() + n);
        const auto k = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(n))) - 1;
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(k), sorted.end());
        hi = std::max(sorted[k], lo + 1);
    }
    const NiceRange r = nice_range(lo, hi);
    lut_thickness->SetTableRange(r.lo, r.hi);
    bar_thickness->SetNumberOfLabels(r.labels);
    rgb_full->SetNumberOfTuples(n);
    rgb_scheme->SetNumberOfTuples(n);
    dE->SetNumberOfValues(n);
    vtkDataArray* arrays[4] = {thickness, rgb_full, rgb_scheme, dE};
    for (size_t i = 0; i < 4; ++i) {
        poly[i]->GetPointData()->Initialize();
        poly[i]->GetPointData()->SetScalars(arrays[i]);
        poly[i]->Modified();
    }
}

void ViewPipeline::set_reference_colours(const std::vector<std::uint8_t>& rgb) {
    std::memcpy(rgb_full->GetPointer(0), rgb.data(), rgb.size());
    rgb_full->Modified();
}

void ViewPipeline::set_scheme_colours(const std::vector<std::uint8_t>& rgb, const std::vector<float>& values) {
    std::memcpy(rgb_scheme->GetPointer(0), rgb.data(), rgb.size());
    rgb_scheme->Modified();
    std::memcpy(dE->GetPointer(0), values.data(), values.size() * sizeof(float));
    dE->Modified();
}

void ViewPipeline::set_dE_range(double hi, int labels) {
    lut_dE->SetTableRange(0, hi);
    bar_dE->SetNumberOfLabels(labels);
    for (auto& p : poly) p->Modified();
}

void ViewPipeline::set_chart(const Figure& fig) {
    auto* scene = chart->GetScene();
    scene->ClearItems();
    chart_keep.clear();
    add_figure_to_scene(scene, fig, chart_keep);
}

void ViewPipeline::set_help(const std::string& text, bool visible) {
    help_text->SetInput(text.c_str());
    {
        // Left-aligned lines, the block centred: Courier advances about 0.6 of the font size.
        size_t longest = 0, start = 0;
        for (size_t k = 0; k <= text.size(); ++k)
            if (k == text.size() || text[k] == '\n') longest = std::max(longest, k - start), start = k + 1;
        const double w = 0.6 * help_text->GetTextProperty()->GetFontSize() * static_cast<double>(longest);
        help_text->SetPosition(std::max(0.01, 0.5 - 0.5 * w / std::max(1, window->GetSize()[0])), 0.55);
    }
    help_text->SetVisibility(visible);
}

void ViewPipeline::set_opacity(double opacity) {
    for (size_t i = 0; i < 4; ++i) actor[i]->GetProperty()->SetOpacity(opacity);
}

void ViewPipeline::set_camera(const ViewerCamera& c) {
    camera->SetPosition(c.position.x, c.position.y, c.position.z);
    camera->SetFocalPoint(c.look_at.x, c.look_at.y, c.look_at.z);
    camera->SetViewUp(c.up.x, c.up.y, c.up.z);
    camera->SetViewAngle(c.fov_deg);
    camera->OrthogonalizeViewUp();
}

Imath::V3d ViewPipeline::eye() const {
    double p[3];
    camera->GetPosition(p);
    return {p[0], p[1], p[2]};
}

std::pair<int, int> ViewPipeline::chart_size() {
    const ViewRect r = view_layout()[kChartPanel];  // a copy: view_layout() returns by value
    int* size = window->GetSize();
    return {std::max(64, static_cast<int>(std::lround((r.x1 - r.x0) * size[0]))),
            std::max(64, static_cast<int>(std::lround((r.y1 - r.y0) * size[1])))};
}

void ViewPipeline::render() {
    for (size_t i = 0; i < 4; ++i) ren[i]->ResetCameraClippingRange();
    window->Render();
}

int ViewPipeline::font(int px) const { return static_cast<int>(std::lround(px * font_scale)); }

}  // namespace plateau::viz
