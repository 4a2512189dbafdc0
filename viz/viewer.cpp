#include "viewer.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindowInteractor.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <tuple>

#include "common/error.h"
#include "display.h"
#include "figure.h"
#include "figure_scene.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "view_layout.h"
#include "view_pipeline.h"
#include "view_recolour.h"

namespace plateau::viz {

std::vector<std::string> viewer_key_help(const ViewerSource& source) {
    std::vector<std::string> k = {
        "n / p         next / previous scheme (view 3, view 4, histogram)",
        "t             films opaque / transparent",
        "i             angle of incidence: from the camera / normal (0 deg)",
    };
    if (source.can_rotate4d)
        k.push_back("] / [         step the 4D rotation (" + source.rotate4d_step + ") forward / back");
    else
        k.push_back("] / [         4D rotation (polytope clusters only)");
    k.insert(k.end(), {
                          "d             dE00 colour range: automatic / fixed",
                          "arrow keys    turn the camera by 15 deg",
                          "r             reset the camera",
                          "s             save a screenshot (plateau-view-N.png)",
                          "h or ?        this help",
                          "q / Esc       quit",
                          "mouse         left: rotate, middle: pan, right / wheel: zoom",
                      });
    return k;
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr size_t kChartPointsPerScheme = 12000;
constexpr int kHistogramBins = 40;
constexpr const char* kDeltaE =
    "\xCE\x94"
    "E00";  // ΔE00 (UTF-8; VTK's FreeType fonts have the glyph)

// --- key handling -----------------------------------------------------------------------------

class ViewerStyle : public vtkInteractorStyleTrackballCamera {
public:
    static ViewerStyle* New();
    vtkTypeMacro(ViewerStyle, vtkInteractorStyleTrackballCamera) std::function<void(const std::string&)> on_key;
    void OnKeyPress() override {
        if (on_key && GetInteractor() && GetInteractor()->GetKeySym()) on_key(GetInteractor()->GetKeySym());
    }
    void OnChar() override {}  // no VTK default keys (w/s/e/3/...): the viewer's keys only
};
vtkStandardNewMacro(ViewerStyle);

/// Canonical key names: the X keysyms, with the characters as aliases.
std::string canonical_key(const std::string& k) {
    if (k == "[") return "bracketleft";
    if (k == "]") return "bracketright";
    if (k == "?") return "question";
    if (k == "Esc" || k == "escape") return "Escape";
    if (k == "left") return "Left";
    if (k == "right") return "Right";
    if (k == "up") return "Up";
    if (k == "down") return "Down";
    return k;
}

bool known_key(const std::string& k) {
    for (const char* s : {"n", "p", "t", "i", "bracketleft", "bracketright", "d", "Left", "Right", "Up", "Down", "r",
                          "s", "h", "question", "q", "Escape"})
        if (k == s) return true;
    return false;
}

// --- the viewer -------------------------------------------------------------------------------

/// What is shown and the interaction: the state of the window (scheme, angles, transparency,
/// 4D step, ΔE00 range), the keys, the frames of the recolouring and what they put in the
/// pipeline.
class Viewer {
public:
    Viewer(const ViewerSource& source, render::VertexColouring& colouring, const ViewerSettings& settings)
        : m_source(source), m_colouring(colouring), m_s(settings), m_worker(source, colouring, m_exposure) {
        m_exposure = settings.exposure_stops;
        m_report.exposure_auto = !settings.exposure_stops;
        m_dE_fixed = settings.dE_max.has_value();
        m_dE_fixed_max = settings.dE_max.value_or(5.0);
        m_scheme = std::min(settings.scheme, colouring.schemes().empty() ? 0 : colouring.schemes().size() - 1);
        m_normal = settings.normal_incidence;
        m_transparent = settings.transparent;
        m_help = settings.show_help;
    }
    ~Viewer() { m_worker.stop(); }

    ViewerReport run();

private:
    void set_mesh(const std::shared_ptr<const render::ThicknessMesh>& mesh) {
        m_mesh = mesh;
        m_pipe.set_mesh(*mesh);
        m_report.vertices = mesh->mesh.positions.size();
        m_report.triangles = mesh->mesh.triangles.size();
    }
    void apply_frame(RecolourFrame f);
    void show_scheme();
    void update_chart();
    void update_texts();
    void update_opacity() { m_pipe.set_opacity(m_transparent ? m_s.film_opacity : 1.0); }
    void render() { m_pipe.render(); }
    void save_screenshot(const std::string& path);

    // recolouring
    void request(bool synchronous);
    void poll_worker();

    // keys and events
    void on_key(const std::string& key, bool scripted);
    /// Camera moves ask the worker for new colours — only when the eye really moved: resetting
    /// the clipping range on every render also modifies the camera.
    void on_camera_modified(vtkObject*, unsigned long, void*) {
        const Imath::V3d e = m_pipe.eye();
        if ((e - m_last_eye).length() > 1e-9 * std::max(1.0, e.length()) || m_normal != m_last_normal ||
            m_step != m_last_step)
            request(false);
    }
    void on_timer(vtkObject*, unsigned long, void*) { poll_worker(); }
    void on_resize(vtkObject*, unsigned long, void*) { update_chart(); }

    const ViewerSource& m_source;
    render::VertexColouring& m_colouring;
    ViewerSettings m_s;
    ViewerReport m_report;

    std::optional<double> m_exposure;
    bool m_dE_fixed = false;
    double m_dE_fixed_max = 5;
    double m_dE_hi = 1;
    size_t m_scheme = 0;
    bool m_normal = false, m_transparent = false, m_help = false;
    int m_step = 0;        ///< requested 4D rotation step
    int m_shown_step = 0;  ///< step of the mesh on screen
    long m_next_id = 1;
    std::string m_message;  ///< one-off message in the status bar
    int m_screenshot_count = 0;
    Imath::V3d m_last_eye{1e300, 0, 0};
    bool m_last_normal = false;
    int m_last_step = -1;

    std::shared_ptr<const render::ThicknessMesh> m_mesh;
    std::optional<RecolourFrame> m_frame;  ///< the frame on screen

    ViewPipeline m_pipe;
    vtkSmartPointer<vtkRenderWindowInteractor> m_interactor;
    RecolourWorker m_worker;
};

void Viewer::apply_frame(RecolourFrame f) {
    if (!f.mesh) return;
    if (f.mesh != m_mesh) set_mesh(f.mesh);
    m_shown_step = f.step;
    if (!f.error.empty()) {
        m_message = f.error;  // the requested step stays, so the next key press goes past it
        if (!m_s.quiet) std::fprintf(stderr, "plateau view: %s\n", f.error.c_str());
    }
    m_pipe.set_reference_colours(f.rgb_full);
    m_report.recolours.push_back(f.timing);
    m_report.stats = f.stats;
    m_report.exposure_stops = m_exposure.value_or(0);
    m_frame = std::move(f);
    show_scheme();
}

/// Puts the chosen scheme's colours and ΔE00 into the arrays, and refreshes ranges, charts, texts.
void Viewer::show_scheme() {
    if (!m_frame || m_frame->rgb.empty()) return;
    const RecolourFrame& f = *m_frame;
    const size_t s = std::min(m_scheme, f.rgb.size() - 1);
    m_pipe.set_scheme_colours(f.rgb[s], f.dE[s]);
    const NiceRange r = nice_range(0, m_dE_fixed ? m_dE_fixed_max : std::max(0.5, f.stats[s].p99));
    m_dE_hi = m_dE_fixed ? m_dE_fixed_max : r.hi;
    m_pipe.set_dE_range(m_dE_hi, m_dE_fixed ? 5 : r.labels);
    update_chart();
    update_texts();
}

void Viewer::update_texts() {
    const auto& schemes = m_colouring.schemes();
    const size_t s = std::min(m_scheme, schemes.empty() ? 0 : schemes.size() - 1);
    const std::string scheme_spec = schemes.empty() ? "-" : schemes[s].spec;
    const std::string nodes = schemes.empty()    ? ""
                              : schemes[s].nodes ? std::to_string(schemes[s].nodes) + " wavelength nodes"
                                                 : "per-film integrated";
    const std::string angle =
        m_normal ? "normal incidence (0 deg) at every vertex" : "angle of incidence from the camera, per vertex";
    const std::string expo =
        "exposure " + fmt("%+.2f", m_exposure.value_or(0)) + " stops" + (m_report.exposure_auto ? " (auto)" : "");
    m_pipe.title[0]->SetInput("1  Film thickness (nm)");
    m_pipe.note[0]->SetInput(m_source.field_label.c_str());
    m_pipe.title[1]->SetInput("2  Reference colour: full (1 nm)");
    m_pipe.note[1]->SetInput(
        (std::to_string(m_colouring.reference_nodes()) + " wavelength nodes\nsRGB via OpenColorIO, " + expo).c_str());
    m_pipe.title[2]->SetInput(("3  Scheme colour: " + scheme_spec).c_str());
    m_pipe.note[2]->SetInput((nodes + "\nsame display transform and exposure").c_str());
    m_pipe.title[3]->SetInput(("4  \xCE\x94"
                               "E00 " +
                               scheme_spec + " vs full")
                                  .c_str());
    std::string note3 = "colour range 0-" + fmt("%g", m_dE_hi) + (m_dE_fixed ? " (fixed)" : " (auto: 99th percentile)");
    if (m_frame && !m_frame->stats.empty()) {
        const auto& st = m_frame->stats[std::min(s, m_frame->stats.size() - 1)];
        note3 += "\nmean " + fmt("%.2f", st.mean) + ", p95 " + fmt("%.2f", st.p95) + ", max " + fmt("%.2f", st.max);
    }
    m_pipe.note[3]->SetInput(note3.c_str());

    std::string status = m_source.label + "  |  " + std::to_string(m_report.vertices) + " vertices  |  " + angle;
    status += "  |  scheme " + std::to_string(s + 1) + "/" + std::to_string(schemes.size());
    if (m_source.can_rotate4d && m_shown_step) status += "  |  4D step " + std::to_string(m_shown_step);
    if (m_transparent) status += "  |  transparent films";
    if (m_frame && m_s.screenshot.empty())
        status += "  |  recolour " + fmt("%.0f", m_frame->timing.total_s * 1e3) + " ms";
    if (!m_message.empty()) status += "  |  " + m_message;
    if (m_s.screenshot.empty()) status += "  |  h: help";
    m_pipe.status->SetInput(status.c_str());

    std::string help = "\n  plateau view: keys\n\n";
    for (const auto& l : viewer_key_help(m_source)) help += "  " + l + "  \n";
    help +=
        "\n  Views 1-4 share one camera. Colours are the reflected colour of a\n"
        "  single film (s and p averaged), recomputed when the camera moves.\n";
    m_pipe.set_help(help, m_help);
}

void Viewer::update_chart() {
    if (!m_frame) return;
    const RecolourFrame& f = *m_frame;
    const auto& schemes = m_colouring.schemes();
    Figure fig;
    std::tie(fig.width, fig.height) = m_pipe.chart_size();
    fig.font_scale = m_pipe.chart_font_scale;

    const auto& thick = f.mesh->thickness_nm;
    const size_t n = thick.size();
    const size_t stride = std::max<size_t>(1, (n + kChartPointsPerScheme - 1) / kChartPointsPerScheme);
    XYPanel scatter;
    scatter.title = kDeltaE + std::string(" against thickness, per vertex");
    scatter.x_label = "film thickness (nm)";
    scatter.y_label = kDeltaE + std::string(" vs full");
    double dmax = 0, emax = 0;
    for (double d : thick) dmax = std::max(dmax, d);
    for (const auto& st : f.stats) emax = std::max(emax, st.max);
    scatter.x_range = std::pair{0.0, nice_ceiling(dmax)};
    scatter.y_range = std::pair{0.0, nice_ceiling(std::max(0.1, emax))};
    // The chosen scheme last, so that it is drawn on top.
    std::vector<size_t> order;
    for (size_t k = 0; k < f.dE.size(); ++k)
        if (k != m_scheme) order.push_back(k);
    order.push_back(std::min(m_scheme, f.dE.size() - 1));
    for (size_t s : order) {
        Series ser;
        ser.label = schemes[s].spec;
        ser.style = Series::Style::Points;
        series_style(s, ser);                     // colour (and marker) by scheme, stable across n/p
        ser.width = s == m_scheme ? 4.0f : 3.0f;  // marker size in pixels
        for (size_t i = 0; i < n; i += stride) {
            ser.x.push_back(thick[i]);
            ser.y.push_back(f.dE[s][i]);
        }
        scatter.series.push_back(std::move(ser));
    }
    if (stride > 1)
        scatter.notes.push_back("every " + std::to_string(stride) + "th of " + std::to_string(n) + " vertices");

    XYPanel hist;
    const size_t s = std::min(m_scheme, f.dE.size() - 1);
    const auto& st = f.stats[s];
    hist.title = "Per-vertex " + std::string(kDeltaE) + ": " + schemes[s].spec;
    hist.x_label = kDeltaE + std::string(" vs full (last bin: ") + fmt("%g", m_dE_hi) + " and above)";
    hist.y_label = "vertices";
    const std::vector<double> dE(f.dE[s].begin(), f.dE[s].end());
    const render::Histogram h = render::histogram(dE, kHistogramBins, m_dE_hi);
    Series bars;
    bars.label = schemes[s].spec;
    bars.style = Series::Style::Bars;
    bars.colour = palette_colour(s);
    for (size_t b = 0; b < h.counts.size(); ++b) {
        bars.x.push_back((static_cast<double>(b) + 0.5) * h.bin_width());
        bars.y.push_back(static_cast<double>(h.counts[b]));
    }
    size_t most = 1;
    for (size_t c : h.counts) most = std::max(most, c);
    hist.y_range = std::pair{0.0, nice_ceiling(1.3 * static_cast<double>(most))};  // room for the notes
    hist.series.push_back(std::move(bars));
    hist.legend = false;
    hist.x_range = std::pair{0.0, m_dE_hi};
    hist.notes = {
        "mean " + fmt("%.2f", st.mean) + "    p95 " + fmt("%.2f", st.p95) + "    max " + fmt("%.2f", st.max),
        std::to_string(st.count) + " vertices, " + (m_normal ? "normal incidence" : "angles from the camera")};
    hist.notes_top_right = true;

    fig.panels = {scatter, hist};
    m_pipe.set_chart(fig);
}

void Viewer::save_screenshot(const std::string& path) {
    const auto t0 = Clock::now();
    render();
    m_report.render_s = seconds_since(t0);
    const RgbImage img = grab_window(m_pipe.window);
    io::write_png(path, img.width, img.height, 3, img.pixels,
                  {{"Software", std::string("Plateau (plateau view, VTK)")},
                   {"plateau:exposure_stops", fmt("%+.3f", m_exposure.value_or(0))},
                   {"plateau:cluster", m_source.label}});
}

// --- recolouring --------------------------------------------------------------------------

void Viewer::request(bool synchronous) {
    RecolourRequest rq;
    rq.id = m_next_id++;
    rq.step = m_step;
    rq.eye = m_pipe.eye();
    rq.normal_incidence = m_normal;
    m_last_eye = rq.eye;
    m_last_normal = m_normal;
    m_last_step = m_step;
    if (synchronous) {
        apply_frame(compute_frame(m_source, m_colouring, m_mesh, m_shown_step, rq, m_exposure));
        return;
    }
    m_worker.post(rq);
}

void Viewer::poll_worker() {
    std::optional<RecolourFrame> f = m_worker.take();
    if (!f) return;
    apply_frame(std::move(*f));
    update_opacity();
    render();
}

// --- keys -------------------------------------------------------------------------------------

void Viewer::on_key(const std::string& raw, bool scripted) {
    const std::string key = canonical_key(raw);
    bool recolour = false, reshow = false;
    const size_t ns = m_colouring.schemes().size();
    m_message.clear();
    if (key == "n" || key == "p") {
        if (ns) m_scheme = (m_scheme + (key == "n" ? 1 : ns - 1)) % ns;
        reshow = true;
    } else if (key == "t") {
        m_transparent = !m_transparent;
        update_opacity();
        reshow = true;
    } else if (key == "i") {
        m_normal = !m_normal;
        recolour = true;
    } else if (key == "bracketright" || key == "bracketleft") {
        if (m_source.can_rotate4d) {
            m_step += key == "bracketright" ? 1 : -1;
            recolour = true;
        } else {
            m_message = "this cluster has no 4D rotation (polytopes only)";
            reshow = true;
        }
    } else if (key == "d") {
        m_dE_fixed = !m_dE_fixed;
        reshow = true;
    } else if (key == "Left" || key == "Right") {
        m_pipe.camera->Azimuth(key == "Left" ? -15 : 15);
        m_pipe.camera->OrthogonalizeViewUp();
    } else if (key == "Up" || key == "Down") {
        m_pipe.camera->Elevation(key == "Up" ? 15 : -15);
        m_pipe.camera->OrthogonalizeViewUp();
    } else if (key == "r") {
        m_pipe.set_camera(m_s.camera);
    } else if (key == "s") {
        char name[64];
        std::snprintf(name, sizeof name, "plateau-view-%d.png", ++m_screenshot_count);
        save_screenshot(name);
        m_message = std::string("saved ") + name;
        if (!m_s.quiet) std::printf("saved %s\n", name);
        reshow = true;
    } else if (key == "h" || key == "question") {
        m_help = !m_help;
        reshow = true;
    } else if (key == "q" || key == "Escape") {
        if (m_interactor) m_interactor->TerminateApp();
        return;
    } else {
        return;  // other keys do nothing
    }
    if (recolour) {
        request(scripted);
        if (!scripted) update_texts();
    } else if (reshow) {
        show_scheme();
        update_texts();
    }
    // Camera keys: the camera observer (or the scripted path below) asks for new colours.
    if (scripted && (key == "Left" || key == "Right" || key == "Up" || key == "Down" || key == "r")) request(true);
    if (!scripted) render();
}

ViewerReport Viewer::run() {
    const bool offscreen = !m_s.screenshot.empty();
    if (m_s.width < 320 || m_s.height < 240 || m_s.width > 8192 || m_s.height > 8192)
        throw Error("--size: " + std::to_string(m_s.width) + "x" + std::to_string(m_s.height) +
                    " is outside 320x240 .. 8192x8192");
    std::vector<std::string> keys;
    for (const auto& k : m_s.keys) {
        const std::string c = canonical_key(k);
        if (!known_key(c))
            throw Error("--keys: '" + k + "': unknown key (known: n p t i [ ] d Left Right Up Down r s h q)");
        keys.push_back(c);
    }
    if (offscreen) io::check_writable_destination(m_s.screenshot, "--screenshot");
    ensure_display();
    m_pipe.build(m_s.width, m_s.height, offscreen);
    m_pipe.set_camera(m_s.camera);
    update_opacity();

    // The first frame synchronously: it fixes the exposure for the whole session.
    request(true);
    for (const auto& k : keys) on_key(k, true);
    update_opacity();

    if (offscreen) {
        save_screenshot(m_s.screenshot);
        m_report.screenshot = m_s.screenshot;
        return m_report;
    }

    m_interactor = vtkSmartPointer<vtkRenderWindowInteractor>::New();
    m_interactor->SetRenderWindow(m_pipe.window);
    vtkNew<ViewerStyle> style;
    style->on_key = [this](const std::string& k) { on_key(k, false); };
    style->SetDefaultRenderer(m_pipe.ren[kThicknessPanel]);
    m_interactor->SetInteractorStyle(style);
    m_interactor->Initialize();
    m_worker.start(m_mesh, m_shown_step);
    m_pipe.camera->AddObserver(vtkCommand::ModifiedEvent, this, &Viewer::on_camera_modified);
    m_interactor->AddObserver(vtkCommand::TimerEvent, this, &Viewer::on_timer);
    m_pipe.window->AddObserver(vtkCommand::WindowResizeEvent, this, &Viewer::on_resize);
    m_interactor->CreateRepeatingTimer(30);
    render();
    m_interactor->Start();
    m_worker.stop();
    return m_report;
}

}  // namespace

ViewerReport run_viewer(const ViewerSource& source, render::VertexColouring& colouring,
                        const ViewerSettings& settings) {
    if (!source.build) throw Error("plateau view: nothing to show (no cluster)");
    Viewer v(source, colouring, settings);
    return v.run();
}

}  // namespace plateau::viz
