#include "line_drawing.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkLight.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyLine.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTubeFilter.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "common/error.h"
#include "display.h"
#include "figure_scene.h"

namespace plateau::viz {

RgbImage render_line_drawing(const LineDrawing& d) {
    if (d.width < 64 || d.height < 64 || d.width > 8192 || d.height > 8192)
        throw Error("line drawing: size " + std::to_string(d.width) + "x" + std::to_string(d.height) +
                    " is outside 64..8192 pixels");
    const int ss = std::clamp(d.supersample, 1, 4);
    ensure_display();
    vtkNew<vtkRenderer> ren;
    ren->SetBackground(d.background[0], d.background[1], d.background[2]);
    // The caption gets a band of its own under the picture, wrapped to the width.
    std::string caption;
    int lines = 0;
    if (!d.caption.empty()) {
        const size_t per_line = size_t(std::max(20.0, d.width / (0.52 * d.caption_font_px)));
        size_t col = 0;
        std::string word;
        const auto flush = [&] {
            if (word.empty()) return;
            if (col > 0 && col + 1 + word.size() > per_line) caption += '\n', col = 0, ++lines;
            if (col > 0) caption += ' ', ++col;
            caption += word;
            col += word.size();
            word.clear();
        };
        for (char ch : d.caption) {
            if (ch == ' ')
                flush();
            else
                word += ch;
        }
        flush();
        ++lines;
    }
    // At least three lines, so drawings with captions of different lengths have equal sizes.
    const int band = lines > 0 ? int(std::lround((std::max(lines, 3) + 0.9) * 1.3 * d.caption_font_px)) : 0;
    vtkNew<vtkRenderWindow> win;
    win->SetOffScreenRendering(1);
    win->SetMultiSamples(0);
    win->SetSize(d.width * ss, (d.height + band) * ss);
    ren->SetViewport(0, double(band) / (d.height + band), 1, 1);
    win->AddRenderer(ren);
    vtkNew<vtkRenderer> caption_ren;
    if (band > 0) {
        caption_ren->SetViewport(0, 0, 1, double(band) / (d.height + band));
        caption_ren->SetBackground(d.background[0], d.background[1], d.background[2]);
        win->AddRenderer(caption_ren);
    }

    for (const auto& p : d.patches) {
        vtkNew<vtkPoints> pts;
        for (const auto& x : p.points) pts->InsertNextPoint(x[0], x[1], x[2]);
        vtkNew<vtkCellArray> tris;
        for (const auto& t : p.triangles) {
            const vtkIdType ids[3] = {t[0], t[1], t[2]};
            tris->InsertNextCell(3, ids);
        }
        vtkNew<vtkPolyData> poly;
        poly->SetPoints(pts);
        poly->SetPolys(tris);
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputData(poly);
        vtkNew<vtkActor> actor;
        actor->SetMapper(mapper);
        actor->GetProperty()->SetColor(p.colour[0], p.colour[1], p.colour[2]);
        actor->GetProperty()->SetOpacity(p.opacity);
        actor->GetProperty()->BackfaceCullingOff();
        if (!p.lit) {
            actor->GetProperty()->SetAmbient(1.0);
            actor->GetProperty()->SetDiffuse(0.0);
            actor->GetProperty()->SetSpecular(0.0);
        } else {
            actor->GetProperty()->SetAmbient(0.35);
            actor->GetProperty()->SetDiffuse(0.65);
            actor->GetProperty()->SetSpecular(0.15);
        }
        ren->AddActor(actor);
    }
    for (const auto& l : d.lines) {
        if (l.points.size() < 2) continue;
        vtkNew<vtkPoints> pts;
        for (const auto& x : l.points) pts->InsertNextPoint(x[0], x[1], x[2]);
        vtkNew<vtkPolyLine> line;
        line->GetPointIds()->SetNumberOfIds(vtkIdType(l.points.size()));
        for (size_t i = 0; i < l.points.size(); ++i) line->GetPointIds()->SetId(vtkIdType(i), vtkIdType(i));
        vtkNew<vtkCellArray> cells;
        cells->InsertNextCell(line);
        vtkNew<vtkPolyData> poly;
        poly->SetPoints(pts);
        poly->SetLines(cells);
        vtkNew<vtkTubeFilter> tube;
        tube->SetInputData(poly);
        tube->SetRadius(l.radius);
        tube->SetNumberOfSides(16);
        tube->CappingOn();
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputConnection(tube->GetOutputPort());
        vtkNew<vtkActor> actor;
        actor->SetMapper(mapper);
        actor->GetProperty()->SetColor(l.colour[0], l.colour[1], l.colour[2]);
        actor->GetProperty()->SetAmbient(0.3);
        actor->GetProperty()->SetDiffuse(0.7);
        actor->GetProperty()->SetSpecular(0.3);
        ren->AddActor(actor);
    }
    for (const auto& m : d.markers) {
        vtkNew<vtkSphereSource> s;
        s->SetCenter(m.centre[0], m.centre[1], m.centre[2]);
        s->SetRadius(m.radius);
        s->SetThetaResolution(32);
        s->SetPhiResolution(32);
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputConnection(s->GetOutputPort());
        vtkNew<vtkActor> actor;
        actor->SetMapper(mapper);
        actor->GetProperty()->SetColor(m.colour[0], m.colour[1], m.colour[2]);
        ren->AddActor(actor);
    }
    vtkCamera* cam = ren->GetActiveCamera();
    cam->SetPosition(d.camera_position[0], d.camera_position[1], d.camera_position[2]);
    cam->SetFocalPoint(d.focal_point[0], d.focal_point[1], d.focal_point[2]);
    cam->SetViewUp(d.view_up[0], d.view_up[1], d.view_up[2]);
    cam->SetViewAngle(d.view_angle_deg);
    if (d.parallel) {
        cam->ParallelProjectionOn();
        cam->SetParallelScale(d.parallel_scale);
    }
    ren->ResetCameraClippingRange();
    vtkNew<vtkTextActor> text;
    if (band > 0) {
        text->SetInput(caption.c_str());
        text->GetTextProperty()->SetFontSize(d.caption_font_px * ss);
        text->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
        text->GetTextProperty()->SetJustificationToLeft();
        text->GetTextProperty()->SetVerticalJustificationToCentered();
        text->GetTextProperty()->SetLineSpacing(1.15);
        text->SetDisplayPosition(int(0.6 * d.caption_font_px * ss), band * ss / 2);
        caption_ren->AddActor2D(text);
    }
    win->Render();
    const RgbImage big = grab_window(win);
    if (ss == 1) return big;
    // Box filter over ss × ss samples, averaged in linear light (IEC 61966-2-1 decoding).
    std::array<double, 256> linear{};
    for (int v = 0; v < 256; ++v) {
        const double e = v / 255.0;
        linear[size_t(v)] = e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
    }
    RgbImage out;
    out.width = big.width / ss;
    out.height = big.height / ss;
    out.pixels.resize(size_t(out.width) * size_t(out.height) * 3);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < 3; ++c) {
                double sum = 0;
                for (int j = 0; j < ss; ++j)
                    for (int i = 0; i < ss; ++i)
                        sum += linear[big.pixels[(size_t(y * ss + j) * size_t(big.width) + size_t(x * ss + i)) * 3 +
                                                 size_t(c)]];
                const double l = sum / (ss * ss);
                const double e = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
                out.pixels[(size_t(y) * size_t(out.width) + size_t(x)) * 3 + size_t(c)] =
                    std::uint8_t(std::lround(std::clamp(e, 0.0, 1.0) * 255));
            }
    return out;
}

}  // namespace plateau::viz
