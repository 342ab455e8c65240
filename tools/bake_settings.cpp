#include "bake_settings.h"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <set>

#include "caustica/baker/error.h"
#include "caustica/format/volume_kind.h"

namespace caustica::cli {

std::string bakeSettingsLine(const SceneDesc& scene, std::size_t light_samples, std::uint64_t photons) {
  const BakeDesc& b = scene.bake;
  const VolumeDesc& v = b.volume;
  char buf[512];
  std::string s = format::volumeTypeName(v.type);
  switch (v.type) {
    case format::VolumeType::Grid: std::snprintf(buf, sizeof buf, " %u^3", v.resolution); break;
    case format::VolumeType::Shells: std::snprintf(buf, sizeof buf, " %u shells of level %u", v.shells, v.level); break;
    case format::VolumeType::Sparse: std::snprintf(buf, sizeof buf, " voxel %g r_b, %u levels", double(v.voxel), v.levels); break;
    case format::VolumeType::Wavefront:
      std::snprintf(buf, sizeof buf, " M = %u rays a side%s", v.rays, v.derivatives ? ", derivatives" : "");
      break;
  }
  s += buf;
  s += std::string(", ") + format::encodingName(v.encoding);
  if (v.encoding == format::Encoding::HarmonicHalf) std::snprintf(buf, sizeof buf, " order %u", v.harmonic_order), s += buf;
  if (v.radius_auto) s += ", radius auto";
  else std::snprintf(buf, sizeof buf, ", radius %g r_b", double(v.radius)), s += buf;
  if (b.adaptive.on) {
    std::snprintf(buf, sizeof buf, "; adaptive light samples to level %u, tolerance %g%s", b.light_level, double(b.adaptive.tolerance),
                  b.adaptive.budget_mb > 0.0 ? (", budget " + std::to_string(int(b.adaptive.budget_mb)) + " MB").c_str() : "");
    s += buf;
  } else {
    std::snprintf(buf, sizeof buf, "; light level %u", b.light_level);
    s += buf;
  }
  std::snprintf(buf, sizeof buf, ": %zu light samples", light_samples);
  s += buf;
  if (!format::volumeHoldsBeams(v.type)) {
    std::snprintf(buf, sizeof buf, "; %llu photons a sample", (unsigned long long)(photons > 0 ? photons : b.photons));
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "; %u bounces, Fresnel %s, symmetry %s", b.max_bounces, b.fresnel ? "on" : "off", b.symmetry.c_str());
  return s + buf;
}

std::vector<std::string> gltfAssetPaths(const std::string& model, const std::vector<const GltfNode*>& casters, const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool folder = fs::is_directory(out, ec) || (!out.empty() && out.back() == '/');
  auto fileName = [](const GltfNode& n) {
    std::string name = n.name.empty() ? "node-" + std::to_string(n.index) : n.name;
    for (char& ch : name)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.')) ch = '_';
    if (name.find_first_not_of('.') == std::string::npos) name = "node-" + std::to_string(n.index);  // not "." or ".."
    return name;
  };
  if (casters.size() == 1 && !folder) return {out};
  if (casters.size() > 1 && fs::path(out).extension() == ".caustic") {
    std::string names;
    for (const GltfNode* n : casters) names += (names.empty() ? "'" : ", '") + gltfNodeLabel(*n) + "'";
    throw Error("'" + model + "' has " + std::to_string(casters.size()) + " casters (" + names +
                "): -o names a folder for one asset each, or --node picks one");
  }
  std::vector<std::string> paths;
  std::set<std::string> taken;
  for (const GltfNode* n : casters) {
    std::string name = fileName(*n);
    if (!taken.insert(name).second) name += "-" + std::to_string(n->index), taken.insert(name);
    paths.push_back((fs::path(out) / (name + ".caustic")).string());
  }
  return paths;
}

}  // namespace caustica::cli
