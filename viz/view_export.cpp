// `plateau view --export`: the viewed mesh with every array the views show, as VTK XML PolyData.
#include <cctype>
#include <cstdio>

#include "common/error.h"
#include "io/display_colour.h"
#include "view_recolour.h"
#include "viewer.h"
#include "vtp_writer.h"

namespace plateau::viz {

namespace {
std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}
}  // namespace

std::string scheme_array_suffix(const std::string& spec) {
    std::string s = spec;
    for (char& c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) c = '_';
    return s;
}

void export_view_vtp(const std::string& path, const render::ThicknessMesh& tm, const render::VertexColouring& c,
                     double exposure_stops, const std::vector<std::pair<std::string, std::string>>& metadata) {
    const auto& m = tm.mesh;
    const size_t n = m.positions.size();
    PLATEAU_CHECK(tm.thickness_nm.size() == n && c.reference_xyz().size() == n && c.cos_incidence().size() == n);
    // One writer for every .vtp Plateau writes (viz/vtp_writer.h): mesh, normals, film ids,
    // thickness_nm; the view adds its per-point arrays.
    VtpOptions o;
    auto scalar = [&](const std::string& name, const std::vector<double>& v) {
        o.point_arrays.push_back({name, 1, std::vector<float>(v.begin(), v.end()), {}});
    };
    auto xyz = [&](const std::string& name, const std::vector<colour::XYZ>& v) {
        o.point_arrays.push_back({name, 3, packed_xyz(v), {}});
    };
    auto rgb = [&](const std::string& name, const std::vector<colour::XYZ>& v) {
        o.point_arrays.push_back(
            {name, 3, {}, io::display_rgb8(io::xyz_to_linear_rec709(packed_xyz(v)), exposure_stops)});
    };
    scalar("cos_incidence", c.cos_incidence());
    rgb("colour_full", c.reference_xyz());
    xyz("XYZ_full", c.reference_xyz());
    std::string names;
    for (const auto& s : c.schemes()) {
        const std::string k = scheme_array_suffix(s.spec);
        rgb("colour_" + k, s.xyz);
        xyz("XYZ_" + k, s.xyz);
        scalar("dE00_" + k, s.dE00);
        names += (names.empty() ? "" : ";") + k + "=" + s.name;
    }
    o.metadata = {
        {"schemes", names},
        {"reference", c.reference_name()},
        {"exposure_stops", fmt("%+.4f", exposure_stops)},
        {"colour_arrays",
         "sRGB display colours through OpenColorIO at the exposure above (as plateau view shows them)"},
        {"dE00_method", "CIEDE2000 of reflected colour vs full, Lab against white " + fmt("%.9f", c.white().x) + "," +
                            fmt("%.9f", c.white().y) + "," + fmt("%.9f", c.white().z)},
    };
    o.metadata.insert(o.metadata.end(), metadata.begin(), metadata.end());
    write_vtp(path, m, &tm.thickness_nm, o);
}

}  // namespace plateau::viz
