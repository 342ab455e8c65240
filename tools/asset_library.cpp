#include "asset_library.h"

#include <algorithm>
#include <cstring>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "caustica/baker/error.h"
#include "caustica/baker/fnv1a.h"
#include "caustica/baker/gltf_scene.h"
#include "caustica/baker/scene.h"
#include "caustica/format/asset.h"
#include "caustica/format/asset_reader.h"
#include "bake_settings.h"
#include "text_file.h"

namespace caustica::cli {
namespace fs = std::filesystem;

namespace {

std::string hex(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", (unsigned long long)v);
  return b;
}

nlohmann::json parseJson(const std::string& path) {
  try {
    return nlohmann::json::parse(readTextFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error("'" + path + "' is not JSON: " + e.what());
  }
}

}  // namespace

std::vector<LibraryEntry> loadLibrary(const std::string& path, const std::string& out_dir) {
  std::vector<LibraryEntry> out;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    // A folder: its scenes, in name order.
    std::vector<fs::path> files;
    for (const fs::directory_entry& e : fs::directory_iterator(path))
      if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    const fs::path dest = out_dir.empty() ? fs::path(path) : fs::path(out_dir);
    for (const fs::path& f : files) {
      const nlohmann::json j = parseJson(f.string());
      if (!j.is_object() || !j.contains("caster")) continue;  // not a scene
      out.push_back(LibraryEntry{fs::absolute(f).string(), fs::absolute(dest / (f.stem().string() + ".caustic")).string(), 0, {}});
    }
    if (out.empty()) throw Error("'" + path + "' holds no scene (*.json with a \"caster\")");
    return out;
  }
  if (!fs::exists(path, ec)) throw Error("no library '" + path + "'");
  const fs::path base = fs::absolute(path).parent_path();
  if (isGltfPath(path)) {  // a glTF file: its casters
    const GltfScene file = readGltfScene(path);
    std::vector<const GltfNode*> casters;
    for (const GltfNode& n : file.nodes)
      if (const GltfCasterChoice c = gltfCasterOf(n); c.kind == GltfCasterChoice::Kind::Dielectric || c.kind == GltfCasterChoice::Kind::Metal)
        casters.push_back(&n);
    if (casters.empty()) throw Error("'" + path + "' has no caster (caustica inspect lists what each node is)");
    const std::vector<std::string> outputs = gltfAssetPaths(path, casters, (out_dir.empty() ? base : fs::path(out_dir)).string() + "/");
    // Each bake names its node: by name where that is unique in the file, else by index.
    auto label = [&](const GltfNode& n) {
      const auto same = std::count_if(file.nodes.begin(), file.nodes.end(), [&](const GltfNode& m) { return m.name == n.name; });
      return n.name.empty() || same > 1 ? "#" + std::to_string(n.index) : n.name;
    };
    for (std::size_t k = 0; k < casters.size(); ++k)
      out.push_back(LibraryEntry{fs::absolute(path).string(), fs::absolute(outputs[k]).lexically_normal().string(), 0, label(*casters[k])});
    return out;
  }
  const nlohmann::json j = parseJson(path);
  if (j.is_object() && j.contains("caster")) {  // one scene
    const fs::path dest = out_dir.empty() ? base : fs::path(out_dir);
    out.push_back(LibraryEntry{fs::absolute(path).string(), fs::absolute(dest / (fs::path(path).stem().string() + ".caustic")).string(), 0, {}});
    return out;
  }
  if (!j.is_object() || !j.contains("assets") || !j["assets"].is_array() || j["assets"].empty())
    throw Error("library '" + path + "': expected {\"assets\": [{\"scene\": ..., \"output\": ...}, ...]} or a scene");
  for (std::size_t k = 0; k < j["assets"].size(); ++k) {
    const nlohmann::json& a = j["assets"][k];
    const std::string where = "library '" + path + "': assets[" + std::to_string(k) + "]";
    if (!a.is_object() || !a.contains("scene") || !a["scene"].is_string() || !a.contains("output") || !a["output"].is_string())
      throw Error(where + " needs \"scene\" and \"output\" (paths)");
    for (const auto& item : a.items())
      if (item.key() != "scene" && item.key() != "output" && item.key() != "shards" && item.key() != "node")
        throw Error(where + ": unknown key '" + item.key() + "'");
    LibraryEntry e{(base / a["scene"].get<std::string>()).lexically_normal().string(),
                   (base / a["output"].get<std::string>()).lexically_normal().string(), 0, {}};
    if (isGltfPath(e.scene) != a.contains("node"))
      throw Error(where + (a.contains("node") ? ": \"node\" names a node of a glTF scene (.gltf, .glb)" : ": a glTF scene needs the \"node\" to bake"));
    if (a.contains("node")) {
      if (!a["node"].is_string() || a["node"].get<std::string>().empty()) throw Error(where + ".node must be a node's name (or \"#N\")");
      e.node = a["node"].get<std::string>();
    }
    if (a.contains("shards")) {
      if (!a["shards"].is_number_unsigned() || a["shards"].get<std::uint64_t>() < 1 || a["shards"].get<std::uint64_t>() > 100000)
        throw Error(where + ".shards must be a whole number from 1");
      e.shards = a["shards"].get<std::uint32_t>();
    }
    for (const LibraryEntry& other : out)
      if (other.output == e.output) throw Error(where + ": output '" + e.output + "' is named twice");
    out.push_back(e);
  }
  return out;
}

std::string toolVersion() { return std::string("caustica ") + CAUSTICA_VERSION + " format " + std::to_string(format::kFormatVersion); }

std::string inputsHash(const LibraryEntry& entry) {
  Fnv1a h;
  auto file = [&](const std::string& path) {
    const std::string bytes = readTextFile(path);
    h.bytes(bytes.data(), bytes.size());
  };
  // A glTF file's geometry is in its buffers, which may be files beside it.
  auto gltf = [&](const GltfScene& model) {
    file(model.path);
    for (const std::string& b : model.buffer_files) file(b);
  };
  if (!entry.node.empty()) {
    const GltfScene model = readGltfScene(entry.scene);
    (void)gltfCaster(model, findGltfNode(model, entry.node));  // Error for a node that is no caster, before any bake starts
    gltf(model);
    h.bytes(entry.node.data(), entry.node.size());
    h.bytes(kGltfBakeDefaults, std::strlen(kGltfBakeDefaults));
  } else {
    const std::string canonical = parseJson(entry.scene).dump();
    h.bytes(canonical.data(), canonical.size());
    const SceneDesc scene = loadScene(entry.scene);  // Error for a bad scene: named before any bake starts
    if (!scene.caster.gltf_node.empty()) gltf(readGltfScene(scene.caster.mesh_path));
    else if (!scene.caster.mesh_path.empty()) file(scene.caster.mesh_path);
  }
  const std::string tool = toolVersion();
  h.bytes(tool.data(), tool.size());
  return hex(h.digest());
}

void writeStamp(const std::string& asset, const std::string& inputs) {
  format::AssetFile f;
  if (format::Status s = format::AssetFile::open(asset, f, format::PayloadCheck::Deferred); !s.ok())
    throw Error("cannot stamp '" + asset + "': " + s.message);
  nlohmann::ordered_json j;
  j["tool"] = toolVersion();
  j["inputs"] = inputs;
  j["scene_hash"] = hex(f.view().header().scene_hash);
  writeTextFile(asset + ".stamp", j.dump() + "\n");
}

bool upToDate(const std::string& asset, const std::string& inputs, std::string* why) {
  auto no = [&](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  std::error_code ec;
  if (!fs::exists(asset, ec)) return no("not built");
  if (!fs::exists(asset + ".stamp", ec)) return no("no stamp");
  nlohmann::json stamp;
  try {
    stamp = nlohmann::json::parse(readTextFile(asset + ".stamp"));
  } catch (...) {
    return no("unreadable stamp");
  }
  if (stamp.value("tool", "") != toolVersion()) return no("baked by " + stamp.value("tool", std::string("another tool")));
  if (stamp.value("inputs", "") != inputs) return no("the scene or its mesh changed");
  format::AssetFile f;
  if (format::Status s = format::AssetFile::open(asset, f, format::PayloadCheck::Deferred); !s.ok()) return no("unreadable: " + s.message);
  if (f.view().shard().present || stamp.value("scene_hash", "") != hex(f.view().header().scene_hash))
    return no("the asset is not the one stamped");
  return true;
}

std::string shardPath(const std::string& asset, std::uint32_t i, std::uint32_t n) {
  return asset + ".shard-" + std::to_string(i) + "-of-" + std::to_string(n);
}

}  // namespace caustica::cli
