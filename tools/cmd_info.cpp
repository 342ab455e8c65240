// caustica info ASSET: the header as one JSON object.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "caustica/baker/error.h"
#include "caustica/constants.h"
#include "caustica/format/asset_reader.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/format/volume_kind.h"
#include "commands.h"
#include "scene_options.h"

namespace caustica::cli {

Run addInfo(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  app.add_option("asset", *path, "asset file (.caustic)")->required();
  return [path]() {
    format::AssetFile file;
    if (format::Status s = format::AssetFile::open(*path, file); !s.ok()) throw Error(s.message);
    const format::AssetView& v = file.view();
    const format::AssetHeader& h = v.header();
    nlohmann::ordered_json j;
    j["format_version"] = v.version();
    j["light_samples"] = v.sampleCount();
    j["geodesic_level"] = h.geodesic_level;
    j["volume_type"] = volumeTypeName(h.volume_type);
    j["bytes"] = v.totalBytes();
    std::uint64_t payload_bytes = 0;
    for (std::size_t i = 0; i < v.sampleCount(); ++i) payload_bytes += v.payloadSize(i);
    j["bytes_per_sample"] = payload_bytes / std::max<std::size_t>(1, v.sampleCount());
    j["encoding"] = format::encodingName(h.encoding);
    if (const std::uint32_t order = format::harmonicOrder(h); order > 0) j["sh_order"] = order;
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
    // The kind's own fields and what its payloads hold (format/volume_kind.h).
    for (const format::PayloadFact& f : format::describePayloads(v)) {
      auto value = [&](double x) -> nlohmann::json {
        if (f.type == format::PayloadFact::Type::Boolean) return x != 0.0;
        if (f.type == format::PayloadFact::Type::Integer) return std::uint64_t(x);
        return f.type == format::PayloadFact::Type::Float ? nlohmann::json(float(x)) : nlohmann::json(x);
      };
      if (!f.list) {
        j[f.key] = value(f.values[0]);
      } else {
        j[f.key] = nlohmann::json::array();
        for (double x : f.values) j[f.key].emplace_back(value(x));
      }
    }
    if (v.hierarchy().adaptive) {
      // Adaptive light samples: how many first appear at each level.
      std::vector<std::uint32_t> per_level(h.geodesic_level + 1, 0);
      for (const format::LightSample& l : v.lights()) ++per_level[format::geodesicLevelOf(l.geodesic_index)];
      j["adaptive"] = {{"base_level", v.hierarchy().base_level}, {"samples_per_level", per_level}};
    }
    if (!format::volumeHoldsBeams(h.volume_type)) j["photons_per_sample"] = h.photons_per_sample;  // beams are traced as rays
    j["seed"] = h.seed;
    j["max_bounces"] = h.max_bounces;
    j["fresnel"] = h.fresnel != 0;
    // v5: the fluence channel (volume caustics) and the medium its light was attenuated by.
    j["channels"] = (h.channels & format::kChannelFluence) != 0 ? nlohmann::ordered_json::array({"irradiance", "fluence"})
                                                                : nlohmann::ordered_json::array({"irradiance"});
    if ((h.channels & format::kChannelFluence) != 0) j["light_extinction"] = h.light_extinction;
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
      d["angle_deg"] = std::acos(std::clamp(dom.cos_angle, -1.0f, 1.0f)) * 180.0 / kPi;
    } else if (dom.type == format::DomainType::List) {
      d["directions"] = dom.directions;
    }
    j["light_domain"] = d;
    if (const format::MeshRecord* mesh = v.mesh()) j["mesh"] = meshReportJson(fromMeshRecord(*mesh), h.material);
    if (v.shard().present)
      j["shard"] = {{"index", v.shard().index + 1}, {"count", v.shard().count}, {"samples_of_the_bake", v.shard().total}};
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016llx", (unsigned long long)h.scene_hash);
    j["scene_hash"] = hash;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  };
}

}  // namespace caustica::cli
