#include "figure.h"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContext2D.h>
#include <vtkContextItem.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRect.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>

#include "common/error.h"
#include "display.h"
#include "figure_scene.h"
#include "io/image_io.h"

namespace plateau::viz {

std::vector<double> nice_ticks(double lo, double hi, int target) {
    std::vector<double> out;
    if (!(hi > lo)) return {lo};
    const double raw = (hi - lo) / std::max(1, target);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (m * mag >= raw) {
            step = m * mag;
            break;
        }
    for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step)
        out.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
    return out;
}

std::array<double, 3> palette_colour(size_t i) {
    static const std::array<double, 3> kTab10[10] = {
        {0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173}, {0.839, 0.153, 0.157},
        {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294}, {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498},
        {0.737, 0.741, 0.133}, {0.090, 0.745, 0.812}};
    return kTab10[i % 10];
}

void series_style(size_t i, Series& s) {
    s.colour = palette_colour(i);
    s.dash = static_cast<Series::Dash>((i / 10) % 4);
    s.marker = static_cast<Series::Marker>((i / 10) % 5);
}

namespace {

std::string tick_label(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

/// Ticks for a log axis over [lo, hi] (lo > 0): the decades when they give at least three,
/// else 1-2-5, else 1-2-3-5-7, else every 1–9 times a power of ten; at most 12 (every n-th decade
/// of a wide range).
std::vector<double> log_ticks(double lo, double hi) {
    std::vector<double> out;
    if (!(lo > 0) || !(hi > lo)) return out;
    const int k0 = int(std::floor(std::log10(lo))), k1 = int(std::ceil(std::log10(hi)));
    const auto within = [&](std::initializer_list<double> mantissas, int every) {
        std::vector<double> v;
        for (int k = k0; k <= k1; ++k)
            for (double m : mantissas) {
                const double t = m * std::pow(10.0, k);
                if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9) && (m != 1 || (k - k0) % every == 0)) v.push_back(t);
            }
        return v;
    };
    out = within({1}, 1);
    if (out.size() > 12) return within({1}, int(out.size() + 11) / 12);
    for (auto mantissas : {std::initializer_list<double>{1, 2, 5}, {1, 2, 3, 5, 7}, {1, 2, 3, 4, 5, 6, 7, 8, 9}})
        if (out.size() < 3) out = within(mantissas, 1);
    return out;
}

/// Sets a log axis's ticks to log_ticks over [lo, hi] (vtkAxis takes their positions as
/// log10 of the values when its log scale is active).
void set_log_ticks(vtkAxis* axis, double lo, double hi) {
    const std::vector<double> ticks = log_ticks(lo, hi);
    if (ticks.size() < 2) return;
    vtkNew<vtkDoubleArray> positions;
    vtkNew<vtkStringArray> labels;
    for (double t : ticks) {
        positions->InsertNextValue(std::log10(t));
        labels->InsertNextValue(tick_label(t));
    }
    axis->SetCustomTickPositions(positions, labels);
}

/// Draws a StripPanel inside its rectangle with the VTK 2D context.
class StripItem : public vtkContextItem {
public:
    static StripItem* New();
    vtkTypeMacro(StripItem, vtkContextItem)

        void Set(const StripPanel* panel, const vtkRectf& rect) {
        m_panel = panel;
        m_rect = rect;
        m_images.clear();
        for (const auto& s : panel->strips) {
            vtkNew<vtkImageData> img;
            const int n = std::max<int>(1, static_cast<int>(s.colours.size()));
            img->SetDimensions(n, 2, 1);
            img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
            auto* p = static_cast<unsigned char*>(img->GetScalarPointer());
            for (int y = 0; y < 2; ++y)
                for (int x = 0; x < n; ++x) {
                    const Rgb8 c = s.colours.empty() ? Rgb8{} : s.colours[static_cast<size_t>(x)];
                    unsigned char* q = p + 3 * (y * n + x);
                    q[0] = c.r;
                    q[1] = c.g;
                    q[2] = c.b;
                }
            m_images.emplace_back(img);
        }
    }

    bool Paint(vtkContext2D* painter) override {
        if (!m_panel) return true;
        const StripPanel& P = *m_panel;
        const float left = m_rect.GetX() + 190, right = m_rect.GetX() + m_rect.GetWidth() - 40;
        const float top = m_rect.GetY() + m_rect.GetHeight() - (P.title.empty() ? 10 : 40);
        const float bottom = m_rect.GetY() + 58 + (P.note.empty() ? 0 : 20);
        const size_t n = P.strips.size();
        if (n == 0 || right <= left || top <= bottom) return true;
        const float pitch = (top - bottom) / static_cast<float>(n);
        const float gap = std::min(8.0f, pitch * 0.15f);

        auto* text = painter->GetTextProp();
        text->SetColor(0.1, 0.1, 0.1);
        text->SetFontFamilyToArial();
        if (!P.title.empty()) {
            text->SetFontSize(20);
            text->SetBold(true);
            text->SetJustificationToLeft();
            text->SetVerticalJustificationToBottom();
            painter->DrawString(m_rect.GetX() + 20, top + 10, P.title.c_str());
            text->SetBold(false);
        }
        for (size_t i = 0; i < n; ++i) {
            const float y1 = top - pitch * static_cast<float>(i), y0 = y1 - pitch + gap;
            painter->DrawImage(vtkRectf(left, y0, right - left, y1 - y0), m_images[i]);
            painter->GetPen()->SetColor(60, 60, 60, 255);
            painter->GetPen()->SetWidth(1);
            painter->GetBrush()->SetOpacity(0);
            painter->DrawRect(left, y0, right - left, y1 - y0);
            text->SetFontSize(15);
            text->SetJustificationToRight();
            text->SetVerticalJustificationToCentered();
            painter->DrawString(left - 10, 0.5f * (y0 + y1), P.strips[i].label.c_str());
        }
        // x axis with ticks in the panel's units.
        const float axis_y = bottom;
        painter->GetPen()->SetColor(30, 30, 30, 255);
        painter->DrawLine(left, axis_y, right, axis_y);
        text->SetFontSize(14);
        text->SetJustificationToCentered();
        text->SetVerticalJustificationToTop();
        for (double t : nice_ticks(P.x_min, P.x_max, 10)) {
            const float x = left + static_cast<float>((t - P.x_min) / (P.x_max - P.x_min)) * (right - left);
            painter->DrawLine(x, axis_y, x, axis_y - 6);
            painter->DrawString(x, axis_y - 9, tick_label(t).c_str());
        }
        text->SetFontSize(15);
        painter->DrawString(0.5f * (left + right), axis_y - 30, P.x_label.c_str());
        if (!P.note.empty()) {
            text->SetFontSize(13);
            text->SetColor(0.3, 0.3, 0.3);
            text->SetJustificationToLeft();
            text->SetVerticalJustificationToBottom();
            painter->DrawString(m_rect.GetX() + 20, m_rect.GetY() + 6, P.note.c_str());
        }
        return true;
    }

private:
    const StripPanel* m_panel = nullptr;
    vtkRectf m_rect;
    std::vector<vtkSmartPointer<vtkImageData>> m_images;
};
vtkStandardNewMacro(StripItem);

/// Draws text lines in a rectangle (notes on a chart, the figure title).
class TextItem : public vtkContextItem {
public:
    static TextItem* New();
    vtkTypeMacro(TextItem, vtkContextItem) std::vector<std::string> lines;
    float x = 0, y = 0;
    int size = 14;
    bool bold = false;
    bool right = false;  ///< x is the right edge of the lines
    bool Paint(vtkContext2D* painter) override {
        auto* t = painter->GetTextProp();
        t->SetFontSize(size);
        t->SetBold(bold);
        t->SetColor(0.15, 0.15, 0.15);
        if (right)
            t->SetJustificationToRight();
        else
            t->SetJustificationToLeft();
        t->SetVerticalJustificationToTop();
        float yy = y;
        for (const auto& l : lines) {
            painter->DrawString(x, yy, l.c_str());
            yy -= static_cast<float>(size) * 1.35f;
        }
        return true;
    }
};
vtkStandardNewMacro(TextItem);

/// A chart's text size of `size` pixels at scale 1, scaled (at least 7 pixels).
int scaled_font(int size, double scale) { return std::max(7, int(std::lround(size * scale))); }

void setup_chart(vtkChartXY* chart, const XYPanel& P, double font_scale) {
    const auto px = [&](int size) { return scaled_font(size, font_scale); };
    chart->SetTitle(P.title);
    chart->GetTitleProperties()->SetFontSize(px(18));
    chart->GetTitleProperties()->SetBold(true);
    chart->SetShowLegend(P.legend && !P.series.empty());
    if (P.legend) {
        using C = XYPanel::Corner;
        const bool left = P.legend_corner == C::TopLeft || P.legend_corner == C::BottomLeft;
        const bool bottom = P.legend_corner == C::BottomRight || P.legend_corner == C::BottomLeft;
        chart->GetLegend()->SetHorizontalAlignment(left ? vtkChartLegend::LEFT : vtkChartLegend::RIGHT);
        chart->GetLegend()->SetVerticalAlignment(bottom ? vtkChartLegend::BOTTOM : vtkChartLegend::TOP);
        if (P.legend_outside) {
            chart->GetLegend()->SetInline(false);
            chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
            chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
        }
        chart->GetLegend()->GetLabelProperties()->SetFontSize(px(14));
    }
    vtkAxis* ax = chart->GetAxis(vtkAxis::BOTTOM);
    vtkAxis* ay = chart->GetAxis(vtkAxis::LEFT);
    ax->SetTitle(P.x_label);
    ay->SetTitle(P.y_label);
    for (vtkAxis* a : {ax, ay}) {
        a->GetTitleProperties()->SetFontSize(px(15));
        a->GetLabelProperties()->SetFontSize(px(13));
    }
    ax->SetLogScale(P.log_x);
    ay->SetLogScale(P.log_y);

    const double floor_log = 1e-6;
    size_t colour_index = 0;
    // The data's extent, for the log axes' ticks when no range is given.
    double x_lo = HUGE_VAL, x_hi = -HUGE_VAL, y_lo = HUGE_VAL, y_hi = -HUGE_VAL;
    for (const auto& s : P.series) {
        vtkNew<vtkTable> table;
        vtkNew<vtkDoubleArray> xs, ys;
        xs->SetName((P.x_label.empty() ? std::string("x") : P.x_label).c_str());
        ys->SetName(s.label.c_str());
        const size_t n = std::min(s.x.size(), s.y.size());
        for (size_t i = 0; i < n; ++i) {
            double xv = s.x[i], yv = s.y[i];
            if (P.log_x) xv = std::max(xv, floor_log);
            if (P.log_y) yv = std::max(yv, floor_log);
            xs->InsertNextValue(xv);
            ys->InsertNextValue(yv);
            x_lo = std::min(x_lo, xv), x_hi = std::max(x_hi, xv), y_lo = std::min(y_lo, yv), y_hi = std::max(y_hi, yv);
        }
        table->AddColumn(xs);
        table->AddColumn(ys);
        const int type = s.style == Series::Style::Points ? vtkChart::POINTS
                         : s.style == Series::Style::Bars ? vtkChart::BAR
                                                          : vtkChart::LINE;
        vtkPlot* plot = chart->AddPlot(type);
        plot->SetInputData(table, 0, 1);
        const auto c = s.colour.value_or(palette_colour(colour_index++));
        plot->SetColor(static_cast<unsigned char>(255 * c[0]), static_cast<unsigned char>(255 * c[1]),
                       static_cast<unsigned char>(255 * c[2]), 255);
        plot->SetWidth(s.width);
        plot->SetLabel(s.label);
        if (s.style == Series::Style::Points) {
            plot->SetWidth(1.0f);
            if (auto* pts = vtkPlotPoints::SafeDownCast(plot)) {
                const int styles[] = {vtkPlotPoints::CIRCLE, vtkPlotPoints::SQUARE, vtkPlotPoints::DIAMOND,
                                      vtkPlotPoints::CROSS, vtkPlotPoints::PLUS};
                pts->SetMarkerStyle(styles[static_cast<int>(s.marker)]);
                pts->SetMarkerSize(s.width);
            }
        } else if (s.style == Series::Style::Line) {
            const int dashes[] = {vtkPen::SOLID_LINE, vtkPen::DASH_LINE, vtkPen::DOT_LINE, vtkPen::DASH_DOT_LINE};
            plot->GetPen()->SetLineType(dashes[static_cast<int>(s.dash)]);
        }
    }
    if (P.x_range) {
        ax->SetBehavior(vtkAxis::FIXED);
        ax->SetRange(P.x_range->first, P.x_range->second);
    }
    if (P.y_range) {
        ay->SetBehavior(vtkAxis::FIXED);
        ay->SetRange(P.y_range->first, P.y_range->second);
    }
    // vtkAxis labels a log axis at 10^(multiples of its own step): 0.42, 0.47, 0.52 … over less
    // than a decade. Round values instead.
    if (P.log_x) set_log_ticks(ax, P.x_range ? P.x_range->first : x_lo, P.x_range ? P.x_range->second : x_hi);
    if (P.log_y) set_log_ticks(ay, P.y_range ? P.y_range->first : y_lo, P.y_range ? P.y_range->second : y_hi);
}

}  // namespace

RgbImage grab_window(vtkRenderWindow* win) {
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(win);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->Update();
    vtkImageData* img = grab->GetOutput();
    int dims[3];
    img->GetDimensions(dims);
    RgbImage out;
    out.width = dims[0];
    out.height = dims[1];
    out.pixels.resize(static_cast<size_t>(dims[0]) * dims[1] * 3);
    const auto* src = static_cast<const unsigned char*>(img->GetScalarPointer());
    const int nc = img->GetNumberOfScalarComponents();
    for (int y = 0; y < dims[1]; ++y)  // VTK rows are bottom to top
        for (int x = 0; x < dims[0]; ++x)
            for (int c = 0; c < 3; ++c)
                out.pixels[(static_cast<size_t>(dims[1] - 1 - y) * dims[0] + x) * 3 + c] =
                    src[(static_cast<size_t>(y) * dims[0] + x) * nc + c];
    return out;
}

void add_figure_to_scene(vtkContextScene* scene, const Figure& fig, std::vector<vtkSmartPointer<vtkObject>>& keep) {
    std::vector<double> w = fig.weights;
    w.resize(fig.panels.size(), 1.0);
    double total = 0;
    for (double v : w) total += v;
    const float title_h = fig.title.empty() ? 0.0f : 44.0f;
    const float avail = static_cast<float>(fig.height) - title_h;

    float y_top = static_cast<float>(fig.height) - title_h;
    for (size_t i = 0; i < fig.panels.size(); ++i) {
        const float h = avail * static_cast<float>(w[i] / total);
        const vtkRectf rect(0, y_top - h, static_cast<float>(fig.width), h);
        if (const auto* sp = std::get_if<StripPanel>(&fig.panels[i])) {
            vtkNew<StripItem> item;
            item->Set(sp, rect);
            scene->AddItem(item);
            keep.emplace_back(item);
        } else {
            const auto& xp = std::get<XYPanel>(fig.panels[i]);
            vtkNew<vtkChartXY> chart;
            chart->SetAutoSize(false);
            chart->SetSize(vtkRectf(rect.GetX() + 10, rect.GetY() + 5, rect.GetWidth() - 30, rect.GetHeight() - 10));
            setup_chart(chart, xp, fig.font_scale);
            scene->AddItem(chart);
            keep.emplace_back(chart);
            if (!xp.notes.empty()) {
                vtkNew<TextItem> notes;
                notes->lines = xp.notes;
                notes->right = xp.notes_top_right;
                const auto sc = static_cast<float>(fig.font_scale);
                notes->x = xp.notes_top_right ? rect.GetX() + rect.GetWidth() - 50 * sc : rect.GetX() + 110 * sc;
                notes->y = rect.GetY() + rect.GetHeight() - 40 * sc;
                notes->size = scaled_font(13, fig.font_scale);
                scene->AddItem(notes);
                keep.emplace_back(notes);
            }
        }
        y_top -= h;
    }
    if (!fig.title.empty()) {
        vtkNew<TextItem> title;
        title->lines = {fig.title};
        title->x = 20;
        title->y = static_cast<float>(fig.height) - 10;
        title->size = 22;
        title->bold = true;
        scene->AddItem(title);
        keep.emplace_back(title);
    }
}

void check_figure_size(const Figure& fig) {
    if (fig.width < 64 || fig.height < 64 || fig.width > 16384 || fig.height > 16384)
        throw Error("figure size " + std::to_string(fig.width) + "x" + std::to_string(fig.height) +
                    " is outside 64..16384 pixels");
}

RgbImage render_figure(const Figure& fig) {
    check_figure_size(fig);
    ensure_display();

    vtkNew<vtkContextView> view;
    view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
    vtkRenderWindow* win = view->GetRenderWindow();
    win->SetOffScreenRendering(1);
    win->SetSize(fig.width, fig.height);
    win->SetMultiSamples(0);

    std::vector<vtkSmartPointer<vtkObject>> keep;
    add_figure_to_scene(view->GetScene(), fig, keep);

    win->Render();
    return grab_window(win);
}

void save_figure_png(const Figure& figure, const std::string& path) {
    const RgbImage img = render_figure(figure);
    io::write_png(path, img.width, img.height, 3, img.pixels, {{"Software", std::string("Plateau (VTK charts)")}});
}

}  // namespace plateau::viz
