// caustica info ASSET: the header as one JSON object.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "caustica/baker/input_error.h"
#include "caustica/format/asset_reader.h"
#include "caustica/format/cell_encoding.h"
#include "commands.h"

namespace caustica::cli {

Run addInfo(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  app.add_option("asset", *path, "asset file (.caustic)")->required();
  return [path]() {
    format::AssetFile file;
    if (format::Status s = format::AssetFile::open(*path, file); !s.ok()) throw InputError(s.message);
    const format::AssetView& v = file.view();
    const format::AssetHeader& h = v.header();
    nlohmann::ordered_json j;
    j["format_version"] = format::kFormatVersion;
    j["light_samples"] = v.sampleCount();
    j["geodesic_level"] = h.geodesic_level;
    j["volume_type"] = h.volume_type == format::VolumeType::Grid ? "grid" : "shells";
    j["bytes"] = v.totalBytes();
    j["bytes_per_sample"] = v.cellsPerSample() * format::cellBytes(h.encoding);
    j["encoding"] = h.encoding == format::Encoding::HalfRgbOct16   ? "half_rgb_oct16"
                    : h.encoding == format::Encoding::Rgb9e5Oct16 ? "rgb9e5_oct16"
                                                                   : "float32_rgb_oct16";
    j["centre"] = h.centre;
    j["bounding_radius"] = h.bounding_radius;
    j["metres_per_unit"] = h.metres_per_unit;
    j["material"] = h.material == format::MaterialType::Dielectric ? "dielectric" : "metal";
    if (h.material == format::MaterialType::Dielectric) {
      j["ior"] = h.ior;
      j["absorption"] = h.absorption;
    } else {
      j["reflectance"] = h.reflectance;
    }
    j["volume_radius"] = h.volume_radius;
    if (h.volume_type == format::VolumeType::Grid) {
      j["grid_resolution"] = h.grid_resolution;
    } else {
      j["shells"] = h.shell_count;
      j["shell_level"] = h.shell_level;
      j["shell_radii"] = v.shellRadii();
    }
    j["photons_per_sample"] = h.photons_per_sample;
    j["seed"] = h.seed;
    j["max_bounces"] = h.max_bounces;
    j["fresnel"] = h.fresnel != 0;
    j["symmetry"] = h.symmetry == format::Symmetry::Sphere ? "sphere" : h.symmetry == format::Symmetry::Axial ? "axial" : "none";
    if (h.symmetry == format::Symmetry::Axial) {
      j["symmetry_axis"] = v.symmetryAxis().axis;
      j["symmetry_reference"] = v.symmetryAxis().reference;
    }
    const format::LightDomain& dom = v.domain();
    nlohmann::ordered_json d;
    d["type"] = dom.type == format::DomainType::Sphere ? "sphere" : dom.type == format::DomainType::Cone ? "cone" : "list";
    if (dom.type == format::DomainType::Cone) {
      d["axis"] = dom.axis;
      d["angle_deg"] = std::acos(std::clamp(dom.cos_angle, -1.0f, 1.0f)) * 180.0 / M_PI;
    } else if (dom.type == format::DomainType::List) {
      d["directions"] = dom.directions;
    }
    j["light_domain"] = d;
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016llx", (unsigned long long)h.scene_hash);
    j["scene_hash"] = hash;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  };
}

}  // namespace caustica::cli
