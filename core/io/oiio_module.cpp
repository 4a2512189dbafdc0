// Plateau — the "oiio" module (io/image_module.h): reading images of any format through
// OpenImageIO.
#include <OpenImageIO/imageio.h>

#include <filesystem>

#include "common/error.h"
#include "common/module.h"
#include "io/image_module.h"

namespace plateau::io {

namespace {

FloatImage oiio_read(const std::string& path) {
    if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw Error(path + ": cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    FloatImage img(spec.width, spec.height, spec.channelnames);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data()))
        throw Error(path + ": cannot read pixels: " + in->geterror());
    for (const auto& p : spec.extra_attribs) {
        const std::string name = p.name().string();
        if (p.type() == OIIO::TypeDesc::STRING)
            img.attributes.push_back({name, std::string(p.get_string())});
        else if (p.type() == OIIO::TypeDesc::INT)
            img.attributes.push_back({name, p.get_int()});
        else if (p.type() == OIIO::TypeDesc::FLOAT)
            img.attributes.push_back({name, p.get_float()});
        else if (p.type() == OIIO::TypeDesc::DOUBLE)
            img.attributes.push_back({name, *static_cast<const double*>(p.data())});
    }
    in->close();
    return img;
}

const OiioModule kTable = {&oiio_read};

}  // namespace

}  // namespace plateau::io

PLATEAU_MODULE_EXPORT(oiio, plateau::io::OiioModule, plateau::io::kTable)
