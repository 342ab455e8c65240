// A glTF file's nodes and materials from its JSON (gltf_scene.h).
#include "caustica/baker/gltf_scene.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "caustica/baker/error.h"

namespace caustica {
namespace {

using Json = nlohmann::json;

constexpr std::uint64_t kMaxJsonBytes = 256ull << 20;  // a scene description, not geometry
constexpr float kSmooth = 0.05f;  // the roughest surface taken as specular (glTF's default roughness is 1)

[[noreturn]] void refuse(const std::string& path, const std::string& what) { throw Error("'" + path + "': " + what, Error::Kind::Input); }

constexpr std::uint32_t kGlbMagic = 0x46546C67u, kJsonChunk = 0x4E4F534Au;  // "glTF", "JSON"

std::uint32_t u32At(const std::string& bytes, std::size_t at) {
  auto b = [&](std::size_t k) { return std::uint32_t(static_cast<unsigned char>(bytes[at + k])); };
  return b(0) | b(1) << 8 | b(2) << 16 | b(3) << 24;
}

// The JSON text of a file's bytes: all of them, or a .glb's first chunk (which the format
// requires to be JSON; the bytes may end after it).
std::string jsonOf(const std::string& bytes, const std::string& path) {
  if (bytes.size() < 4 || u32At(bytes, 0) != kGlbMagic) {
    if (bytes.size() > kMaxJsonBytes) refuse(path, "a glTF JSON of more than 256 MB");
    return bytes;
  }
  if (bytes.size() < 20 || u32At(bytes, 4) != 2) refuse(path, "a .glb that is not glTF 2 (header)");
  if (u32At(bytes, 16) != kJsonChunk) refuse(path, "a .glb whose first chunk is not JSON");
  const std::uint64_t length = u32At(bytes, 12);
  if (length > kMaxJsonBytes) refuse(path, "a glTF JSON of more than 256 MB");
  if (length > bytes.size() - 20) refuse(path, "a .glb whose JSON chunk runs past the file");
  return bytes.substr(20, std::size_t(length));
}

// A file's bytes up to the end of its JSON: a .glb's header and JSON chunk (not its geometry).
std::string jsonBytesOfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) refuse(path, "cannot open the file");
  in.seekg(0, std::ios::end);
  const std::uint64_t size = std::uint64_t(in.tellg());
  in.seekg(0);
  std::string head(std::size_t(std::min<std::uint64_t>(size, 20)), '\0');
  in.read(head.data(), std::streamsize(head.size()));
  std::uint64_t wanted = size;
  if (head.size() == 20 && u32At(head, 0) == kGlbMagic) wanted = std::min<std::uint64_t>(size, 20 + std::uint64_t(u32At(head, 12)));
  if (wanted > kMaxJsonBytes + 20) refuse(path, "a glTF JSON of more than 256 MB");
  std::string bytes(std::size_t(wanted), '\0');
  in.seekg(0);
  in.read(bytes.data(), std::streamsize(wanted));
  if (!in) refuse(path, "cannot read the file");
  return bytes;
}

// Typed reads with the glTF default where a key is absent; a present key of the wrong type or a
// non-finite number is an error naming it.
struct Reader {
  const std::string& path;
  float number(const Json& o, const char* key, float fallback, const std::string& where) const {
    if (!o.is_object() || !o.contains(key)) return fallback;
    const Json& v = o[key];
    if (!v.is_number() || !std::isfinite(v.get<double>())) refuse(path, where + ": '" + key + "' is not a finite number");
    return float(v.get<double>());
  }
  template <int N>
  void numbers(const Json& o, const char* key, float* out, const std::string& where) const {
    if (!o.is_object() || !o.contains(key)) return;
    const Json& v = o[key];
    if (!v.is_array() || v.size() != N) refuse(path, where + ": '" + key + "' is not " + std::to_string(N) + " numbers");
    for (int k = 0; k < N; ++k) {
      if (!v[std::size_t(k)].is_number() || !std::isfinite(v[std::size_t(k)].get<double>()))
        refuse(path, where + ": '" + key + "' holds a value that is not a finite number");
      out[k] = float(v[std::size_t(k)].get<double>());
    }
  }
  int index(const Json& o, const char* key, std::size_t count, const std::string& where) const {
    if (!o.is_object() || !o.contains(key)) return -1;
    return indexValue(o[key], count, where + ": '" + key + "'");
  }
  // An array element that must be an index below `count`.
  int indexValue(const Json& v, std::size_t count, const std::string& what) const {
    if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || std::uint64_t(v.get<std::int64_t>()) >= count)
      refuse(path, what + " is not an index below " + std::to_string(count));
    return int(v.get<std::int64_t>());
  }
  const Json& array(const Json& o, const char* key) const {
    static const Json empty = Json::array();
    if (!o.contains(key)) return empty;
    if (!o[key].is_array()) refuse(path, std::string("'") + key + "' is not an array");
    return o[key];
  }
};

GltfMaterial readMaterial(const Reader& r, const Json& m, int index) {
  GltfMaterial g;
  g.index = index;
  const std::string where = "material " + std::to_string(index);
  if (!m.is_object()) refuse(r.path, where + " is not an object");
  if (m.contains("name") && m["name"].is_string()) g.name = m["name"].get<std::string>();
  const Json none = Json::object();
  const Json& pbr = m.contains("pbrMetallicRoughness") ? m["pbrMetallicRoughness"] : none;
  r.numbers<4>(pbr, "baseColorFactor", &g.base_colour.x, where);
  g.metallic = r.number(pbr, "metallicFactor", 1.0f, where);
  g.roughness = r.number(pbr, "roughnessFactor", 1.0f, where);
  g.textured = pbr.is_object() && pbr.contains("baseColorTexture");
  const Json& ext = m.contains("extensions") && m["extensions"].is_object() ? m["extensions"] : none;
  auto extension = [&](const char* name) -> const Json& { return ext.contains(name) ? ext[name] : none; };
  const Json& transmission = extension("KHR_materials_transmission");
  g.transmission = r.number(transmission, "transmissionFactor", 0.0f, where);
  g.ior = r.number(extension("KHR_materials_ior"), "ior", 1.5f, where);
  const Json& volume = extension("KHR_materials_volume");
  g.thickness = r.number(volume, "thicknessFactor", 0.0f, where);
  g.attenuation_distance = volume.is_object() && volume.contains("attenuationDistance")
                               ? r.number(volume, "attenuationDistance", 0.0f, where)
                               : std::numeric_limits<float>::infinity();
  r.numbers<3>(volume, "attenuationColor", &g.attenuation_colour.x, where);
  g.dispersion = r.number(extension("KHR_materials_dispersion"), "dispersion", 0.0f, where);
  g.textured |= (transmission.is_object() && transmission.contains("transmissionTexture")) ||
                (volume.is_object() && volume.contains("thicknessTexture"));
  return g;
}

glm::mat4 localTransform(const Reader& r, const Json& n, const std::string& where) {
  if (n.contains("matrix")) {
    float m[16];
    r.numbers<16>(n, "matrix", m, where);
    return glm::make_mat4(m);  // column-major, as glTF stores it
  }
  float t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
  r.numbers<3>(n, "translation", t, where);
  r.numbers<4>(n, "rotation", q, where);
  r.numbers<3>(n, "scale", s, where);
  const glm::quat rotation(q[3], q[0], q[1], q[2]);  // glTF: x, y, z, w
  const float ql = glm::length(glm::vec4(q[0], q[1], q[2], q[3]));
  if (!(std::fabs(ql - 1.0f) < 1e-3f)) refuse(r.path, where + ": 'rotation' is not a unit quaternion");
  glm::mat4 m = glm::mat4_cast(glm::normalize(rotation));
  for (int k = 0; k < 3; ++k) m[k] *= s[k];
  m[3] = glm::vec4(t[0], t[1], t[2], 1.0f);
  return m;
}

// Where assimp 5.2's glTF 2 reader puts each mesh's primitives in its list of meshes. It loads
// objects lazily, in the order they are first referenced: the shown scene's nodes in order, each
// node's children (recursively) before its own mesh; then the skins' joints and the animations'
// target nodes. Meshes never reached are not loaded (kNotLoaded). `total`: the primitives loaded.
// (mesh_import.cpp checks the vertex counts of the part it imports, should another assimp differ.)
constexpr std::uint32_t kNotLoaded = UINT32_MAX;

std::vector<std::uint32_t> assimpMeshOrder(const Reader& r, const Json& doc, int scene, std::uint32_t& total) {
  const Json &nodes = r.array(doc, "nodes"), &meshes = r.array(doc, "meshes");
  std::vector<std::uint32_t> first(meshes.size(), kNotLoaded);
  std::vector<char> seen(nodes.size(), 0);
  total = 0;
  // Node::Read: children first, then the mesh (an explicit stack: a deep hierarchy must not
  // exhaust ours). Each entry is a node and whether its children were pushed.
  auto reach = [&](int root) {
    std::vector<std::pair<int, bool>> stack{{root, false}};
    while (!stack.empty()) {
      auto [node, expanded] = stack.back();
      stack.pop_back();
      if (!expanded) {
        if (seen[std::size_t(node)]) continue;
        seen[std::size_t(node)] = 1;
        stack.push_back({node, true});
        const Json& children = r.array(nodes[std::size_t(node)], "children");
        for (auto c = children.rbegin(); c != children.rend(); ++c)
          if (c->is_number_unsigned() && c->get<std::uint64_t>() < nodes.size()) stack.push_back({int(c->get<std::uint64_t>()), false});
        continue;
      }
      const Json& n = nodes[std::size_t(node)];
      if (!n.contains("mesh") || !n["mesh"].is_number_unsigned() || n["mesh"].get<std::uint64_t>() >= meshes.size()) continue;
      const std::size_t m = std::size_t(n["mesh"].get<std::uint64_t>());
      if (first[m] != kNotLoaded) continue;
      first[m] = total;
      total += std::uint32_t(r.array(meshes[m], "primitives").size());
    }
  };
  auto reachAll = [&](const Json& list) {
    for (const Json& v : list)
      if (v.is_number_unsigned() && v.get<std::uint64_t>() < nodes.size()) reach(int(v.get<std::uint64_t>()));
  };
  const Json& scenes = r.array(doc, "scenes");
  if (scene >= 0 && std::size_t(scene) < scenes.size()) reachAll(r.array(scenes[std::size_t(scene)], "nodes"));
  for (const Json& skin : r.array(doc, "skins")) reachAll(r.array(skin, "joints"));
  for (const Json& a : r.array(doc, "animations"))
    for (const Json& c : r.array(a, "channels"))
      if (c.is_object() && c.contains("target") && c["target"].is_object() && c["target"].contains("node"))
        reachAll(Json::array({c["target"]["node"]}));
  return first;
}

}  // namespace

float dispersedIor(float n_d, float dispersion, float nm) noexcept {
  if (!(dispersion > 0.0f)) return n_d;
  const float abbe = 20.0f / dispersion;
  return std::max(1.0f, n_d + (n_d - 1.0f) / abbe * (523655.0f / (nm * nm) - 1.5168f));
}

bool isGltfPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return ext == ".gltf" || ext == ".glb";
}

GltfScene readGltfScene(const std::string& path) { return parseGltfScene(jsonBytesOfFile(path), path); }

GltfScene parseGltfScene(const std::string& bytes, const std::string& path) {
  Json doc;
  try {
    doc = Json::parse(jsonOf(bytes, path));
  } catch (const Json::exception& e) {
    refuse(path, std::string("not glTF JSON (") + e.what() + ")");
  }
  if (!doc.is_object()) refuse(path, "not a glTF object");
  const Reader r{path};
  const Json& asset = doc.contains("asset") ? doc["asset"] : Json();
  if (!asset.is_object() || !asset.contains("version") || !asset["version"].is_string() ||
      asset["version"].get<std::string>().rfind("2", 0) != 0)
    refuse(path, "not glTF 2 (asset.version)");
  const Json &nodes = r.array(doc, "nodes"), &meshes = r.array(doc, "meshes"), &materials = r.array(doc, "materials");
  const Json &scenes = r.array(doc, "scenes"), &animations = r.array(doc, "animations");
  GltfScene out;
  out.path = path;
  // The scene shown: the file's, else the first; without scenes every node no other lists.
  std::vector<int> roots;
  out.scene = doc.contains("scene") ? r.index(doc, "scene", scenes.size(), "the file") : scenes.empty() ? -1 : 0;
  std::vector<int> parent(nodes.size(), -1);
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (!nodes[k].is_object()) refuse(path, "node " + std::to_string(k) + " is not an object");
    for (const Json& c : r.array(nodes[k], "children")) {
      const int child = r.indexValue(c, nodes.size(), "node " + std::to_string(k) + ": a child");
      if (parent[std::size_t(child)] >= 0 || child == int(k)) refuse(path, "node " + std::to_string(child) + " has two parents or is its own");
      parent[std::size_t(child)] = int(k);
    }
  }
  if (out.scene >= 0) {
    for (const Json& n : r.array(scenes[std::size_t(out.scene)], "nodes"))
      roots.push_back(r.indexValue(n, nodes.size(), "scene " + std::to_string(out.scene) + ": a node"));
  } else {
    for (std::size_t k = 0; k < nodes.size(); ++k)
      if (parent[k] < 0) roots.push_back(int(k));
  }
  // Each mesh's first primitive in assimp's list of meshes (it makes one of each primitive).
  std::vector<std::uint32_t> first_primitive = assimpMeshOrder(r, doc, out.scene, out.primitives);
  const Json& accessors = r.array(doc, "accessors");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  for (const Json& b : r.array(doc, "buffers"))
    if (b.is_object() && b.contains("uri") && b["uri"].is_string() && b["uri"].get<std::string>().rfind("data:", 0) != 0)
      out.buffer_files.push_back((folder / b["uri"].get<std::string>()).lexically_normal().string());
  std::set<int> targeted;
  for (const Json& a : animations)
    for (const Json& c : r.array(a, "channels"))
      if (c.is_object() && c.contains("target")) {
        const int n = r.index(c["target"], "node", nodes.size(), "an animation channel");
        if (n >= 0) targeted.insert(n);
      }
  // Depth first; a node met again is a cycle (a node is its own ancestor) or listed twice.
  std::vector<char> seen(nodes.size(), 0);
  struct Visit {
    int node;
    glm::mat4 parent;
    bool animated;
  };
  std::vector<Visit> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, glm::mat4(1.0f), false});
  while (!stack.empty()) {
    const Visit v = stack.back();
    stack.pop_back();
    if (seen[std::size_t(v.node)]) refuse(path, "node " + std::to_string(v.node) + " is reached twice (a node its own ancestor?)");
    seen[std::size_t(v.node)] = 1;
    const Json& n = nodes[std::size_t(v.node)];
    const std::string where = "node " + std::to_string(v.node);
    GltfNode g;
    g.index = v.node;
    if (n.contains("name") && n["name"].is_string()) g.name = n["name"].get<std::string>();
    g.world = v.parent * localTransform(r, n, where);
    for (int k = 0; k < 3; ++k) g.scale[k] = glm::length(glm::vec3(g.world[k]));
    g.animated = v.animated || targeted.count(v.node) != 0;
    g.skinned = n.contains("skin");
    g.mesh = r.index(n, "mesh", meshes.size(), where);
    if (g.mesh >= 0) {
      const Json& mesh = meshes[std::size_t(g.mesh)];
      g.first_primitive = first_primitive[std::size_t(g.mesh)];
      for (const Json& p : r.array(mesh, "primitives")) {
        const std::string prim = "mesh " + std::to_string(g.mesh) + " primitive";
        const int m = r.index(p, "material", materials.size(), prim);
        g.materials.push_back(m >= 0 ? readMaterial(r, materials[std::size_t(m)], m) : GltfMaterial{});
        // Its POSITION accessor's count, 0 where the file does not say (the import then finds
        // whatever assimp does: the listing needs no geometry).
        const Json& attributes = p.is_object() && p.contains("attributes") && p["attributes"].is_object() ? p["attributes"] : Json::object();
        const Json* position = attributes.contains("POSITION") && attributes["POSITION"].is_number_unsigned() &&
                                       attributes["POSITION"].get<std::uint64_t>() < accessors.size()
                                   ? &accessors[std::size_t(attributes["POSITION"].get<std::uint64_t>())]
                                   : nullptr;
        const bool counted = position != nullptr && position->is_object() && position->contains("count") &&
                             (*position)["count"].is_number_unsigned();
        g.primitive_vertices.push_back(counted ? (*position)["count"].get<std::uint64_t>() : 0);
      }
    }
    const Json& children = r.array(n, "children");
    for (auto c = children.rbegin(); c != children.rend(); ++c) stack.push_back({int(c->get<std::int64_t>()), g.world, g.animated});
    out.nodes.push_back(std::move(g));
  }
  return out;
}

GltfCasterChoice gltfCasterOf(const GltfNode& node) {
  GltfCasterChoice c;
  auto decide = [&](GltfCasterChoice::Kind kind, const std::string& why) {
    c.kind = kind, c.why = why;
    return c;
  };
  char buf[256];
  if (node.mesh < 0) return decide(GltfCasterChoice::Kind::NotACaster, "no mesh");
  if (node.materials.empty()) return decide(GltfCasterChoice::Kind::NotACaster, "a mesh without primitives");
  if (node.skinned) return decide(GltfCasterChoice::Kind::Refused, "a skinned mesh: its shape follows a skeleton's pose; bake a posed copy");
  for (const GltfMaterial& m : node.materials)
    if (m.index != node.materials[0].index)
      return decide(GltfCasterChoice::Kind::Refused, "primitives of different materials: a caster has one; split the mesh by material");
  const GltfMaterial& m = node.materials[0];
  const std::string moving = node.animated ? "; animated: baked at its rest transform (the engine poses the asset)" : "";
  if (m.transmission > 0.0f) {
    if (m.roughness > kSmooth) {
      std::snprintf(buf, sizeof buf, "rough transmission (roughness %g > %g; glTF's default is 1, glass sets roughnessFactor 0): "
                                     "the baker traces specular paths only", double(m.roughness), double(kSmooth));
      return decide(GltfCasterChoice::Kind::Refused, buf);
    }
    if (!(m.thickness > 0.0f))
      return decide(GltfCasterChoice::Kind::Refused, "thin-walled transmission (no KHR_materials_volume thickness): a sheet bends "
                                                     "no light into a caustic; give it a thickness to bake it as solid glass");
    if (!(m.ior >= 1.0f)) return decide(GltfCasterChoice::Kind::Refused, "an IOR below 1");
    for (int k = 0; k < 3; ++k)
      if (!(m.attenuation_colour[k] > 0.0f) && std::isfinite(m.attenuation_distance))
        return decide(GltfCasterChoice::Kind::Refused, "an attenuation colour of 0 in a channel absorbs all of it at any depth");
    if (std::isfinite(m.attenuation_distance) && !(m.attenuation_distance > 0.0f))
      return decide(GltfCasterChoice::Kind::Refused, "an attenuation distance that is not > 0");
    c.material.type = format::MaterialType::Dielectric;
    for (int k = 0; k < 3; ++k) {
      c.material.ior[k] = dispersedIor(m.ior, m.dispersion, kGltfChannelNm[k]);
      // Beer-Lambert: sigma = -ln(colour) / distance (colour above 1 would add light: clamped).
      c.material.absorption[k] =
          std::isfinite(m.attenuation_distance) ? -std::log(std::min(1.0f, m.attenuation_colour[k])) / m.attenuation_distance : 0.0f;
    }
    std::snprintf(buf, sizeof buf, "solid glass: transmission %g%s, IOR %g%s, thickness %g", double(m.transmission),
                  m.transmission < 1.0f ? " (baked as 1: the rest is the surface's diffuse light)" : "", double(m.ior),
                  m.dispersion > 0.0f ? " dispersed per channel" : "", double(m.thickness));
    return decide(GltfCasterChoice::Kind::Dielectric, buf + moving + (m.textured ? "; textures ignored (their factors used)" : ""));
  }
  if (m.metallic >= 0.999f) {
    if (m.roughness > kSmooth) {
      // (glTF's default material is one: metallic 1, roughness 1)
      std::snprintf(buf, sizeof buf, "a rough metal (roughness %g > %g) scatters light, it focuses none%s", double(m.roughness),
                    double(kSmooth), m.index < 0 ? " (glTF's default material)" : "");
      return decide(GltfCasterChoice::Kind::NotACaster, buf);
    }
    c.material.type = format::MaterialType::Metal;
    c.material.reflectance = glm::vec3(m.base_colour);  // a metal's F0 is its base colour
    return decide(GltfCasterChoice::Kind::Metal, "a smooth metal: reflectance its base colour" + moving +
                                                     (m.textured ? "; textures ignored (their factors used)" : ""));
  }
  std::snprintf(buf, sizeof buf, "opaque (transmission 0, metallic %g)", double(m.metallic));
  return decide(GltfCasterChoice::Kind::NotACaster, buf);
}

std::string gltfNodeLabel(const GltfNode& node) { return node.name.empty() ? "#" + std::to_string(node.index) : node.name; }

const GltfNode& findGltfNode(const GltfScene& scene, const std::string& label) {
  // A node's name first (a node may be named "#2"); then "#N", node N.
  const GltfNode* found = nullptr;
  for (const GltfNode& n : scene.nodes) {
    if (n.name != label) continue;
    if (found != nullptr)
      refuse(scene.path, "two nodes are named '" + label + "' (nodes " + std::to_string(found->index) + " and " +
                             std::to_string(n.index) + "): name one by its index, \"#" + std::to_string(n.index) + "\"");
    found = &n;
  }
  if (found == nullptr && label.size() > 1 && label[0] == '#')
    for (const GltfNode& n : scene.nodes)
      if (label == "#" + std::to_string(n.index)) found = &n;
  if (found != nullptr) return *found;
  std::string casters;
  for (const GltfNode& n : scene.nodes) {
    const GltfCasterChoice c = gltfCasterOf(n);
    if (c.kind == GltfCasterChoice::Kind::Dielectric || c.kind == GltfCasterChoice::Kind::Metal)
      casters += (casters.empty() ? "" : ", ") + ("'" + gltfNodeLabel(n) + "'");
  }
  refuse(scene.path, "no node '" + label + "' in the scene shown (its casters: " + (casters.empty() ? "none" : casters) + ")");
}

CasterDesc gltfCaster(const GltfScene& scene, const GltfNode& node, bool material_given) {
  const GltfCasterChoice choice = gltfCasterOf(node);
  const std::string label = "node '" + gltfNodeLabel(node) + "'";
  const bool caster = choice.kind == GltfCasterChoice::Kind::Dielectric || choice.kind == GltfCasterChoice::Kind::Metal;
  // A material stated by the scene makes a caster of a node refused for its material alone; a
  // node without triangles of one shape (no mesh, a skin, mixed materials) is never one.
  const bool geometry_refused = node.mesh < 0 || node.materials.empty() || node.skinned;
  if (!caster && (geometry_refused || !material_given))
    refuse(scene.path, label + " is no caster: " + choice.why +
                           (geometry_refused ? "" : " (a scene file's caster.material with a 'type' bakes it anyway)"));
  if (node.first_primitive == kNotLoaded)
    refuse(scene.path, label + ": the mesh importer (assimp) loads only the nodes of the file's \"scene\" (or scene 0), and "
                                   "this file has none; add a scene listing the node");
  CasterDesc c;
  c.shape = CasterDesc::Shape::Mesh;
  c.mesh_path = scene.path;
  c.gltf_node = gltfNodeLabel(node);
  c.mesh_part.first = node.first_primitive;
  c.mesh_part.count = std::uint32_t(node.materials.size());
  c.mesh_part.file_meshes = scene.primitives;
  c.mesh_part.vertices = node.primitive_vertices;
  c.transform.has_matrix = true;
  c.transform.world_from_mesh = node.world;
  if (caster) c.material = choice.material;
  return c;
}

}  // namespace caustica
