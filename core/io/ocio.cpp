// Plateau — colour management: the calls into the "image" module, which holds OpenColorIO
// (io/ocio_module.cpp, io/image_module.h).
#include "io/ocio.h"

#include "common/module.h"
#include "io/atomic_file.h"
#include "io/image_module.h"

namespace plateau::io {

namespace {
const ImageModule& module() { return modules::table<ImageModule>("image"); }
}  // namespace

std::string ocio_config_text() { return module().ocio_config_text(); }

void write_ocio_config(const std::string& path) { write_text_file(path, ocio_config_text()); }

void ocio_convert(std::span<float> rgb, std::string_view from, std::string_view to) {
    module().ocio_convert(rgb, from, to);
}

void ocio_display(std::span<float> rgb, double exposure_stops, std::string_view from, std::string_view display,
                  std::string_view view) {
    module().ocio_display(rgb, exposure_stops, from, display, view);
}

std::string ocio_image_config_text(const ImageLook& look) { return module().ocio_image_config_text(look); }

void write_ocio_image_config(const std::string& path, const ImageLook& look) {
    write_text_file(path, ocio_image_config_text(look));
}

void ocio_display_image(std::span<float> rgb, const ImageLook& look, std::string_view view, std::string_view from) {
    module().ocio_display_image(rgb, look, view, from);
}

std::string ocio_description() { return module().ocio_description(); }

}  // namespace plateau::io
