#pragma once
// glTF 2.0 files with real geometry for tests: a geodesic ball (an icosahedron subdivided, on the
// unit sphere, with its exact normals) and a cube, in one binary buffer written beside the .gltf
// or as a .glb's BIN chunk; nodes and materials are the test's JSON.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace caustica::testing {

struct TestMesh {
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint32_t> indices;
};

// An icosahedron subdivided `level` times, projected to the unit sphere.
inline TestMesh geodesicBall(int level) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  TestMesh m;
  for (const glm::vec3 v : {glm::vec3(-1, t, 0), glm::vec3(1, t, 0), glm::vec3(-1, -t, 0), glm::vec3(1, -t, 0), glm::vec3(0, -1, t),
                            glm::vec3(0, 1, t), glm::vec3(0, -1, -t), glm::vec3(0, 1, -t), glm::vec3(t, 0, -1), glm::vec3(t, 0, 1),
                            glm::vec3(-t, 0, -1), glm::vec3(-t, 0, 1)})
    m.positions.push_back(glm::normalize(v));
  m.indices = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
               3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto middle = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      if (auto it = mid.find(key); it != mid.end()) return it->second;
      m.positions.push_back(glm::normalize(m.positions[a] + m.positions[b]));
      return mid[key] = std::uint32_t(m.positions.size() - 1);
    };
    std::vector<std::uint32_t> next;
    for (std::size_t k = 0; k < m.indices.size(); k += 3) {
      const std::uint32_t a = m.indices[k], b = m.indices[k + 1], c = m.indices[k + 2];
      const std::uint32_t ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    m.indices = std::move(next);
  }
  m.normals = m.positions;
  return m;
}

// A unit cube (corners at +-0.5), faces wound outwards, without normals.
inline TestMesh unitCube() {
  TestMesh m;
  for (int k = 0; k < 8; ++k) m.positions.emplace_back(k & 1 ? 0.5f : -0.5f, k & 2 ? 0.5f : -0.5f, k & 4 ? 0.5f : -0.5f);
  m.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return m;
}

// A glTF document under construction: meshes added as buffer data, the rest set in `doc`.
class GltfWriter {
 public:
  GltfWriter() {
    doc["asset"] = {{"version", "2.0"}};
    doc["scene"] = 0;
    doc["scenes"] = nlohmann::json::array({{{"nodes", nlohmann::json::array()}}});
    doc["nodes"] = doc["meshes"] = doc["materials"] = doc["accessors"] = doc["bufferViews"] = nlohmann::json::array();
  }

  // A mesh of one primitive with material `material` (-1: none); returns the mesh index.
  int addMesh(const TestMesh& m, int material) {
    nlohmann::json attributes;
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const glm::vec3& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    attributes["POSITION"] = accessor(m.positions.data(), m.positions.size() * 12, 5126, m.positions.size(), "VEC3",
                                      {{"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}});
    if (!m.normals.empty()) attributes["NORMAL"] = accessor(m.normals.data(), m.normals.size() * 12, 5126, m.normals.size(), "VEC3", {});
    nlohmann::json primitive{{"attributes", attributes},
                             {"indices", accessor(m.indices.data(), m.indices.size() * 4, 5125, m.indices.size(), "SCALAR", {})}};
    if (material >= 0) primitive["material"] = material;
    doc["meshes"].push_back({{"primitives", nlohmann::json::array({primitive})}});
    return int(doc["meshes"].size()) - 1;
  }
  // Raw data as an accessor (animation times and values).
  int accessor(const void* data, std::size_t bytes, int component, std::size_t count, const char* type, nlohmann::json extra) {
    while (bin_.size() % 4 != 0) bin_ += '\0';
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}});
    bin_.append(static_cast<const char*>(data), bytes);
    extra["bufferView"] = doc["bufferViews"].size() - 1;
    extra["componentType"] = component, extra["count"] = count, extra["type"] = type;
    doc["accessors"].push_back(extra);
    return int(doc["accessors"].size()) - 1;
  }
  // A node in the scene's roots (or a child of `parent`); returns its index.
  int addNode(nlohmann::json node, int parent = -1) {
    doc["nodes"].push_back(std::move(node));
    const int index = int(doc["nodes"].size()) - 1;
    if (parent < 0) doc["scenes"][0]["nodes"].push_back(index);
    else doc["nodes"][std::size_t(parent)]["children"].push_back(index);
    return index;
  }

  // FOLDER/NAME.gltf with its buffer in FOLDER/NAME.bin.
  void writeGltf(const std::string& folder, const std::string& name) {
    nlohmann::json d = doc;
    d["buffers"] = nlohmann::json::array({{{"uri", name + ".bin"}, {"byteLength", bin_.size()}}});
    std::ofstream(folder + "/" + name + ".bin", std::ios::binary) << bin_;
    std::ofstream(folder + "/" + name + ".gltf") << d.dump();
  }
  // FOLDER/NAME.glb: the JSON chunk and the BIN chunk.
  void writeGlb(const std::string& folder, const std::string& name) {
    nlohmann::json d = doc;
    d["buffers"] = nlohmann::json::array({{{"byteLength", bin_.size()}}});
    std::string json = d.dump(), bin = bin_;
    while (json.size() % 4 != 0) json += ' ';
    while (bin.size() % 4 != 0) bin += '\0';
    std::string out;
    auto u32 = [&](std::uint32_t v) {
      for (int k = 0; k < 4; ++k) out += char((v >> (8 * k)) & 0xFFu);
    };
    u32(0x46546C67u), u32(2), u32(std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
    u32(std::uint32_t(json.size())), u32(0x4E4F534Au);
    out += json;
    u32(std::uint32_t(bin.size())), u32(0x004E4942u);
    out += bin;
    std::ofstream(folder + "/" + name + ".glb", std::ios::binary) << out;
  }

  nlohmann::json doc;

 private:
  std::string bin_;
};

// The materials the tests use, as glTF JSON.
inline nlohmann::json glassMaterial(float ior, float thickness = 1.0f) {
  nlohmann::json ext{{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}}, {"KHR_materials_ior", {{"ior", ior}}}};
  if (thickness > 0.0f) ext["KHR_materials_volume"] = {{"thicknessFactor", thickness}};
  return {{"name", "glass"}, {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.0}}}, {"extensions", ext}};
}

}  // namespace caustica::testing
