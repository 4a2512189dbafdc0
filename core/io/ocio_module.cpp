// Plateau — the OpenColorIO half of the "image" module (io/image_module.h): Plateau's config,
// built in code, and the processors applied to pixels.
#include <OpenColorIO/OpenColorIO.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <sstream>

#include "common/error.h"
#include "io/image_module.h"
#include "io/ocio.h"

namespace OCIO = OCIO_NAMESPACE;

namespace plateau::io {
namespace {

OCIO::BuiltinTransformRcPtr builtin(const char* style, OCIO::TransformDirection dir = OCIO::TRANSFORM_DIR_FORWARD) {
    auto t = OCIO::BuiltinTransform::Create();
    t->setStyle(style);
    t->setDirection(dir);
    return t;
}

/// The look of a rendered image: exposure, then gamut compression, in linear Rec.709.
OCIO::TransformRcPtr image_look_transform(const ImageLook& look) {
    auto g = OCIO::GroupTransform::Create();
    const double k = std::exp2(look.exposure_stops);
    auto m = OCIO::MatrixTransform::Create();
    const double mat[16] = {k, 0, 0, 0, 0, k, 0, 0, 0, 0, k, 0, 0, 0, 0, 1};
    m->setMatrix(mat);
    g->appendTransform(m);
    if (look.gamut_compress) {
        const GamutCompression gc;
        const double p[7] = {gc.limit[0],     gc.limit[1],     gc.limit[2], gc.threshold[0],
                             gc.threshold[1], gc.threshold[2], gc.power};
        g->appendTransform(OCIO::FixedFunctionTransform::Create(OCIO::FIXED_FUNCTION_ACES_GAMUT_COMP_13, p, 7));
    }
    return g;
}

std::string look_description(const ImageLook& look) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "this image: exposure %+.4f stops (x%.6g)%s", look.exposure_stops,
                  std::exp2(look.exposure_stops),
                  look.gamut_compress ? ", then gamut compression into Rec.709 (ACES 1.3 algorithm in lin_rec709)"
                                      : ", no gamut compression");
    return buf;
}

/// The Plateau config; with `look`, the config of one rendered image (see ocio.h).
OCIO::ConstConfigRcPtr build_config(const ImageLook* look = nullptr) {
    auto config = OCIO::Config::CreateRaw()->createEditableCopy();
    config->setMajorVersion(2);
    config->setMinorVersion(1);
    config->setName("plateau");
    config->setDescription("Plateau built-in config (OCIO built-in transforms only; reference ACES2065-1)");
    config->clearColorSpaces();
    config->clearDisplays();
    config->clearViewTransforms();

    auto add_scene = [&](const char* name, const char* family, const char* desc, OCIO::ConstTransformRcPtr to_ref,
                         OCIO::ConstTransformRcPtr from_ref) {
        auto cs = OCIO::ColorSpace::Create(OCIO::REFERENCE_SPACE_SCENE);
        cs->setName(name);
        cs->setFamily(family);
        cs->setDescription(desc);
        if (to_ref) cs->setTransform(to_ref, OCIO::COLORSPACE_DIR_TO_REFERENCE);
        if (from_ref) cs->setTransform(from_ref, OCIO::COLORSPACE_DIR_FROM_REFERENCE);
        config->addColorSpace(cs);
    };

    {
        auto cs = OCIO::ColorSpace::Create(OCIO::REFERENCE_SPACE_SCENE);
        cs->setName("ACES2065-1");
        cs->setFamily("ACES");
        cs->setDescription("ACES AP0 linear (the reference space)");
        config->addColorSpace(cs);
    }
    add_scene(kACEScg, "ACES", "ACES AP1 linear", builtin("ACEScg_to_ACES2065-1"), nullptr);
    add_scene(kXYZ_D65, "Utility", "CIE XYZ with D65 white", nullptr, builtin("UTILITY - ACES-AP0_to_CIE-XYZ-D65_BFD"));
    auto to_rec709 = OCIO::GroupTransform::Create();
    to_rec709->appendTransform(builtin("ACEScg_to_ACES2065-1", OCIO::TRANSFORM_DIR_INVERSE));
    to_rec709->appendTransform(builtin("UTILITY - ACES-AP1_to_LINEAR-REC709_BFD"));
    add_scene(kLinearRec709, "Utility", "scene-linear Rec.709 / sRGB primaries, D65 white", nullptr, to_rec709);
    {
        // OpenImageIO reads every OpenEXR file as colour space "Linear": the alias lets
        // `oiiotool --ociodisplay` take Plateau's EXRs (lin_rec709) without from=.
        auto cs = config->getColorSpace(kLinearRec709)->createEditableCopy();
        cs->addAlias("Linear");
        config->addColorSpace(cs);
    }
    {
        auto g = OCIO::GroupTransform::Create();
        g->appendTransform(to_rec709);
        auto curve = OCIO::ExponentWithLinearTransform::Create();
        curve->setGamma({2.4, 2.4, 2.4, 1.0});
        curve->setOffset({0.055, 0.055, 0.055, 0.0});
        curve->setDirection(OCIO::TRANSFORM_DIR_INVERSE);
        g->appendTransform(curve);
        add_scene(kSRGBTexture, "Utility", "sRGB encoded (IEC 61966-2-1) Rec.709 primaries", nullptr, g);
    }
    {
        auto cs = OCIO::ColorSpace::Create(OCIO::REFERENCE_SPACE_SCENE);
        cs->setName("raw");
        cs->setFamily("Utility");
        cs->setIsData(true);
        cs->setDescription("data, not colour: never converted");
        config->addColorSpace(cs);
    }
    {
        auto cs = OCIO::ColorSpace::Create(OCIO::REFERENCE_SPACE_DISPLAY);
        cs->setName("sRGB - Display");
        cs->setFamily("Display");
        cs->setDescription("sRGB display (IEC 61966-2-1), from CIE XYZ D65");
        cs->setTransform(builtin("DISPLAY - CIE-XYZ-D65_to_sRGB"), OCIO::COLORSPACE_DIR_FROM_REFERENCE);
        config->addColorSpace(cs);
    }
    {
        auto vt = OCIO::ViewTransform::Create(OCIO::REFERENCE_SPACE_SCENE);
        vt->setName("Un-tone-mapped");
        vt->setDescription("scene XYZ D65 to display XYZ D65 unchanged");
        vt->setTransform(builtin("UTILITY - ACES-AP0_to_CIE-XYZ-D65_BFD"), OCIO::VIEWTRANSFORM_DIR_FROM_REFERENCE);
        config->addViewTransform(vt);
    }
    {
        // The ACES 1.0 output transform (RRT + ODT) for SDR video, 100 nit, Rec.709 limited: a
        // filmic tone scale (mid grey 0.18 → 10 nit) whose highlights roll off towards white.
        auto vt = OCIO::ViewTransform::Create(OCIO::REFERENCE_SPACE_SCENE);
        vt->setName(kViewACES);
        vt->setDescription("ACES 1.0 output transform, SDR video (RRT + ODT), to display XYZ D65");
        vt->setTransform(builtin("ACES-OUTPUT - ACES2065-1_to_CIE-XYZ-D65 - SDR-VIDEO_1.0"),
                         OCIO::VIEWTRANSFORM_DIR_FROM_REFERENCE);
        config->addViewTransform(vt);
    }
    const char* looks = "";
    if (look) {
        auto l = OCIO::Look::Create();
        l->setName(kImageLook);
        l->setProcessSpace(kLinearRec709);
        l->setDescription(look_description(*look).c_str());
        l->setTransform(image_look_transform(*look));
        config->addLook(l);
        looks = kImageLook;
    }
    config->addDisplayView(kDisplaySRGB, kViewStandard, "Un-tone-mapped", "sRGB - Display", looks, "", "");
    config->addDisplayView(kDisplaySRGB, kViewACES, kViewACES, "sRGB - Display", looks, "", "");
    config->addDisplayView(kDisplaySRGB, "Raw", "raw", "");
    config->setActiveDisplays(kDisplaySRGB);
    config->setActiveViews((std::string(kViewStandard) + ", " + kViewACES + ", Raw").c_str());

    config->setRole(OCIO::ROLE_SCENE_LINEAR, kLinearRec709);
    config->setRole(OCIO::ROLE_DEFAULT, kLinearRec709);
    config->setRole(OCIO::ROLE_REFERENCE, "ACES2065-1");
    config->setRole(OCIO::ROLE_INTERCHANGE_SCENE, "ACES2065-1");
    config->setRole(OCIO::ROLE_INTERCHANGE_DISPLAY, kXYZ_D65);
    config->setRole(OCIO::ROLE_DATA, "raw");
    config->setRole(OCIO::ROLE_COLOR_PICKING, kSRGBTexture);
    config->setRole(OCIO::ROLE_TEXTURE_PAINT, kSRGBTexture);
    config->validate();
    return config;
}

struct State {
    std::mutex mutex;
    OCIO::ConstConfigRcPtr config;
    std::map<std::string, OCIO::ConstConfigRcPtr> image_configs;  // by look_key
    std::map<std::string, OCIO::ConstCPUProcessorRcPtr> processors;
};

std::string look_key(const ImageLook& look) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g|%d", look.exposure_stops, look.gamut_compress ? 1 : 0);
    return buf;
}

State& state() {
    static State s;
    return s;
}

OCIO::ConstConfigRcPtr config_locked(State& s) {
    if (!s.config) {
        try {
            s.config = build_config();
        } catch (const OCIO::Exception& e) {
            throw Error(std::string("OpenColorIO: cannot build the Plateau config: ") + e.what());
        }
    }
    return s.config;
}

OCIO::ConstConfigRcPtr image_config_locked(State& s, const ImageLook& look) {
    const std::string key = look_key(look);
    auto it = s.image_configs.find(key);
    if (it != s.image_configs.end()) return it->second;
    OCIO::ConstConfigRcPtr c;
    try {
        c = build_config(&look);
    } catch (const OCIO::Exception& e) {
        throw Error(std::string("OpenColorIO: cannot build the image config: ") + e.what());
    }
    if (s.image_configs.size() < 64) s.image_configs.emplace(key, c);
    return c;
}

void apply_processor(const OCIO::ConstCPUProcessorRcPtr& cpu, std::span<float> rgb) {
    PLATEAU_CHECK(rgb.size() % 3 == 0);
    // OCIO processes an image line by line; one line of millions of pixels is ~40x slower than
    // the same pixels as lines of a few thousand (measured: 520 ms vs 14 ms for 1920x1080), so
    // the buffer is presented as an image of 2048-pixel lines plus a last partial line.
    const long n = static_cast<long>(rgb.size() / 3), w = 2048, full_lines = n / w, rest = n % w;
    if (full_lines > 0) {
        OCIO::PackedImageDesc desc(rgb.data(), w, full_lines, 3);
        cpu->apply(desc);
    }
    if (rest > 0) {
        OCIO::PackedImageDesc desc(rgb.data() + 3 * w * full_lines, rest, 1, 3);
        cpu->apply(desc);
    }
}

}  // namespace

namespace ocio_impl {
std::string config_text() {
    auto& s = state();
    std::lock_guard lock(s.mutex);
    std::ostringstream os;
    config_locked(s)->serialize(os);
    return os.str();
}

void convert(std::span<float> rgb, std::string_view from, std::string_view to) {
    auto& s = state();
    OCIO::ConstCPUProcessorRcPtr cpu;
    {
        std::lock_guard lock(s.mutex);
        const std::string key = "cs|" + std::string(from) + "|" + std::string(to);
        auto it = s.processors.find(key);
        if (it == s.processors.end()) {
            try {
                auto proc = config_locked(s)->getProcessor(std::string(from).c_str(), std::string(to).c_str());
                it = s.processors.emplace(key, proc->getOptimizedCPUProcessor(OCIO::OPTIMIZATION_DEFAULT)).first;
            } catch (const OCIO::Exception& e) {
                throw Error("OpenColorIO: cannot convert '" + std::string(from) + "' to '" + std::string(to) +
                            "': " + e.what());
            }
        }
        cpu = it->second;
    }
    apply_processor(cpu, rgb);
}

void display(std::span<float> rgb, double exposure_stops, std::string_view from, std::string_view display,
             std::string_view view) {
    auto& s = state();
    OCIO::ConstCPUProcessorRcPtr cpu;
    {
        std::lock_guard lock(s.mutex);
        // Processors are cached per (exposure, source, display, view): building one costs far more
        // than applying it to a few thousand colours (plateau view re-colours on every camera move).
        char stops[32];
        std::snprintf(stops, sizeof stops, "%.17g", exposure_stops);
        const std::string key =
            "dv|" + std::string(stops) + "|" + std::string(from) + "|" + std::string(display) + "|" + std::string(view);
        auto it = s.processors.find(key);
        if (it != s.processors.end()) {
            cpu = it->second;
        } else {
            try {
                auto cfg = config_locked(s);
                auto group = OCIO::GroupTransform::Create();
                auto ec = OCIO::ExposureContrastTransform::Create();
                ec->setStyle(OCIO::EXPOSURE_CONTRAST_LINEAR);
                ec->setExposure(exposure_stops);
                group->appendTransform(ec);
                auto dv = OCIO::DisplayViewTransform::Create();
                dv->setSrc(std::string(from).c_str());
                dv->setDisplay(std::string(display).c_str());
                dv->setView(std::string(view).c_str());
                group->appendTransform(dv);
                cpu = cfg->getProcessor(group)->getOptimizedCPUProcessor(OCIO::OPTIMIZATION_DEFAULT);
            } catch (const OCIO::Exception& e) {
                throw Error("OpenColorIO: display transform '" + std::string(display) + "/" + std::string(view) +
                            "' from '" + std::string(from) + "': " + e.what());
            }
            if (s.processors.size() < 256) s.processors.emplace(key, cpu);
        }
    }
    apply_processor(cpu, rgb);
}

std::string image_config_text(const ImageLook& look) {
    auto& s = state();
    std::lock_guard lock(s.mutex);
    std::ostringstream os;
    image_config_locked(s, look)->serialize(os);
    return os.str();
}

void display_image(std::span<float> rgb, const ImageLook& look, std::string_view view, std::string_view from) {
    auto& s = state();
    OCIO::ConstCPUProcessorRcPtr cpu;
    {
        std::lock_guard lock(s.mutex);
        const std::string key = "img|" + look_key(look) + "|" + std::string(from) + "|" + std::string(view);
        auto it = s.processors.find(key);
        if (it != s.processors.end()) {
            cpu = it->second;
        } else {
            try {
                // Exactly what `oiiotool --ociodisplay sRGB VIEW` does with the written config:
                // the display/view transform, whose view applies the look "plateau_image".
                auto dv = OCIO::DisplayViewTransform::Create();
                dv->setSrc(std::string(from).c_str());
                dv->setDisplay(kDisplaySRGB);
                dv->setView(std::string(view).c_str());
                cpu = image_config_locked(s, look)->getProcessor(dv)->getOptimizedCPUProcessor(
                    OCIO::OPTIMIZATION_DEFAULT);
            } catch (const OCIO::Exception& e) {
                throw Error("OpenColorIO: image display transform 'sRGB/" + std::string(view) + "' from '" +
                            std::string(from) + "': " + e.what());
            }
            if (s.processors.size() < 256) s.processors.emplace(key, cpu);
        }
    }
    apply_processor(cpu, rgb);
}

std::string description() { return std::string("OpenColorIO ") + OCIO::GetVersion() + ", Plateau built-in config"; }

}  // namespace ocio_impl

}  // namespace plateau::io
