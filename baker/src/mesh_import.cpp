// Mesh files through assimp, in this process (mesh_import.h). The only file with assimp headers.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/DefaultLogger.hpp>
#include <assimp/LogStream.hpp>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "caustica/baker/error.h"
#include "caustica/baker/mesh_import.h"

namespace caustica {
namespace {

// assimp's warnings and errors, kept for the mesh report: a glTF whose indices run past its
// vertices loses those faces inside the importer, and this is the only place that says so.
class WarningStream : public Assimp::LogStream {
 public:
  explicit WarningStream(std::vector<std::string>& out) : out_(out) {}
  void write(const char* message) override {
    std::string m(message);
    while (!m.empty() && (m.back() == '\n' || m.back() == '\r')) m.pop_back();
    // "Warn,  T0: text" -> "text"
    if (const std::size_t colon = m.find(": "); colon != std::string::npos && colon < 16) m.erase(0, colon + 2);
    if (out_.size() < 16 && std::find(out_.begin(), out_.end(), m) == out_.end()) out_.push_back(m);
  }

 private:
  std::vector<std::string>& out_;
};

// assimp's logger is one global: one import at a time in this process attaches to it.
std::mutex g_logger;

struct LoggerScope {
  explicit LoggerScope(std::vector<std::string>& warnings) {
    Assimp::DefaultLogger::create("", Assimp::Logger::NORMAL, 0);
    Assimp::DefaultLogger::get()->attachStream(new WarningStream(warnings), Assimp::Logger::Warn | Assimp::Logger::Err);
  }
  ~LoggerScope() { Assimp::DefaultLogger::kill(); }  // deletes the stream too
};

}  // namespace

RawMesh importMeshInProcess(const std::string& path, const MeshPart& part) {
  if (!std::filesystem::is_regular_file(path)) throw Error("mesh file '" + path + "' not found");
  RawMesh mesh;
  std::lock_guard<std::mutex> lock(g_logger);
  const LoggerScope logger(mesh.warnings);
  Assimp::Importer importer;
  // Triangulate polygons and, for the whole file, bake node transforms into the vertices (a
  // part stays in its own coordinates). No normals are generated and nothing is welded here: the
  // file's own normals decide the default shading mode, and mesh_topology.h welds by position
  // with a stated tolerance.
  const unsigned flags = aiProcess_Triangulate | (part.whole() ? aiProcess_PreTransformVertices : 0u);
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr) throw Error("cannot read mesh '" + path + "': " + importer.GetErrorString());

  // The part: the meshes asked for, checked against what the caller read from the file.
  unsigned first = 0, end = scene->mNumMeshes;
  if (!part.whole()) {
    auto mismatch = [&](const std::string& what) {
      throw Error("mesh '" + path + "': assimp's meshes do not match the file's primitives (" + what + ")");
    };
    if (part.file_meshes != 0 && scene->mNumMeshes != part.file_meshes)
      mismatch(std::to_string(scene->mNumMeshes) + " meshes, the file lists " + std::to_string(part.file_meshes) + " primitives");
    if (std::uint64_t(part.first) + part.count > scene->mNumMeshes)
      mismatch("primitives " + std::to_string(part.first) + " to " + std::to_string(part.first + part.count - 1) + " asked of " +
               std::to_string(scene->mNumMeshes));
    for (unsigned k = 0; k < part.vertices.size() && k < part.count; ++k)
      if (part.vertices[k] != 0 && scene->mMeshes[part.first + k]->mNumVertices != part.vertices[k])
        mismatch("primitive " + std::to_string(part.first + k) + " has " + std::to_string(scene->mMeshes[part.first + k]->mNumVertices) +
                 " vertices, the file's accessor " + std::to_string(part.vertices[k]));
    first = part.first, end = part.first + part.count;
  }

  bool any_normals = false;
  for (unsigned m = first; m < end; ++m) any_normals = any_normals || scene->mMeshes[m]->mNormals != nullptr;
  for (unsigned m = first; m < end; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const auto base = std::uint32_t(mesh.positions.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      // A non-finite coordinate is a corrupt file, not a modelling flaw: no triangle of it can be
      // placed, and dropping them would bake what is left of the mesh as if it were the model.
      if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
        throw Error("mesh '" + path + "' is corrupt: vertex " + std::to_string(v) + " of its mesh " + std::to_string(m) +
                    " (as imported) has a non-finite coordinate (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " +
                    std::to_string(p.z) + ")");
      mesh.positions.emplace_back(p.x, p.y, p.z);
      if (!any_normals) continue;
      glm::vec3 n(0.0f);
      if (am->mNormals != nullptr) n = glm::vec3(am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z);
      if (!std::isfinite(n.x + n.y + n.z)) n = glm::vec3(0.0f);
      mesh.normals.push_back(n);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      // Points and lines carry no light; an index past the vertices (a broken file that the
      // importer let through) cannot be placed: both are dropped, counted.
      bool ok = face.mNumIndices == 3;
      for (unsigned k = 0; ok && k < 3; ++k) ok = face.mIndices[k] < am->mNumVertices;
      if (!ok) {
        ++mesh.dropped_faces;
        continue;
      }
      mesh.triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
    }
  }
  if (mesh.triangles.empty())
    throw Error("mesh '" + path + "' has no triangles" +
                (mesh.dropped_faces > 0 ? " (" + std::to_string(mesh.dropped_faces) +
                                              " faces dropped as broken: indices past the vertices, points or lines)"
                                        : std::string()));
  return mesh;
}

std::string encodeMeshPart(const MeshPart& part) {
  std::string s = std::to_string(part.first) + "," + std::to_string(part.count) + "," + std::to_string(part.file_meshes);
  for (std::uint64_t v : part.vertices) s += "," + std::to_string(v);
  return s;
}

bool decodeMeshPart(const std::string& text, MeshPart& out) {
  std::vector<std::uint64_t> values;
  const char* p = text.c_str();
  while (*p != '\0') {
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(p, &end, 10);
    if (end == p || errno != 0 || (*end != ',' && *end != '\0')) return false;
    values.push_back(v);
    p = *end == ',' ? end + 1 : end;
  }
  if (values.size() < 3 || values[0] > UINT32_MAX || values[1] > UINT32_MAX || values[2] > UINT32_MAX) return false;
  out.first = std::uint32_t(values[0]), out.count = std::uint32_t(values[1]), out.file_meshes = std::uint32_t(values[2]);
  out.vertices.assign(values.begin() + 3, values.end());
  return out.vertices.empty() || out.vertices.size() == out.count;
}

namespace {
constexpr char kWireMagic[8] = {'C', 'A', 'U', 'S', 'M', 'S', 'H', '1'};
}  // namespace

void encodeRawMesh(const RawMesh& mesh, std::string& out) {
  const std::uint64_t counts[5] = {mesh.positions.size(), mesh.normals.size(), mesh.triangles.size(), mesh.dropped_faces,
                                   mesh.warnings.size()};
  out.assign(kWireMagic, sizeof kWireMagic);
  out.append(reinterpret_cast<const char*>(counts), sizeof counts);
  out.append(reinterpret_cast<const char*>(mesh.positions.data()), mesh.positions.size() * sizeof(glm::vec3));
  out.append(reinterpret_cast<const char*>(mesh.normals.data()), mesh.normals.size() * sizeof(glm::vec3));
  out.append(reinterpret_cast<const char*>(mesh.triangles.data()), mesh.triangles.size() * sizeof(glm::uvec3));
  for (const std::string& w : mesh.warnings) {
    const auto n = std::uint32_t(w.size());
    out.append(reinterpret_cast<const char*>(&n), sizeof n);
    out.append(w);
  }
}

bool decodeRawMesh(const std::string& bytes, RawMesh& out) {
  std::uint64_t counts[5];
  if (bytes.size() < sizeof kWireMagic + sizeof counts || std::memcmp(bytes.data(), kWireMagic, sizeof kWireMagic) != 0)
    return false;
  std::memcpy(counts, bytes.data() + sizeof kWireMagic, sizeof counts);
  // Each count is bounded by the message itself before any size is multiplied.
  const std::uint64_t payload = bytes.size() - sizeof kWireMagic - sizeof counts;
  if (counts[0] > payload || counts[1] > payload || counts[2] > payload || counts[4] > payload) return false;
  if (counts[1] != 0 && counts[1] != counts[0]) return false;
  const std::uint64_t arrays = (counts[0] + counts[1]) * sizeof(glm::vec3) + counts[2] * sizeof(glm::uvec3);
  if (payload < arrays) return false;
  const char* p = bytes.data() + sizeof kWireMagic + sizeof counts;
  out.positions.resize(counts[0]);
  out.normals.resize(counts[1]);
  out.triangles.resize(counts[2]);
  out.dropped_faces = counts[3];
  // (An empty array's data() may be null, which memcpy must not get even for no bytes.)
  if (counts[0] > 0) std::memcpy(out.positions.data(), p, counts[0] * sizeof(glm::vec3));
  p += counts[0] * sizeof(glm::vec3);
  if (counts[1] > 0) std::memcpy(out.normals.data(), p, counts[1] * sizeof(glm::vec3));
  p += counts[1] * sizeof(glm::vec3);
  if (counts[2] > 0) std::memcpy(out.triangles.data(), p, counts[2] * sizeof(glm::uvec3));
  p += counts[2] * sizeof(glm::uvec3);
  const char* end = bytes.data() + bytes.size();
  out.warnings.clear();
  for (std::uint64_t k = 0; k < counts[4]; ++k) {
    std::uint32_t n;
    if (end - p < 4) return false;
    std::memcpy(&n, p, 4);
    p += 4;
    if (std::uint64_t(end - p) < n) return false;
    out.warnings.emplace_back(p, n);
    p += n;
  }
  if (p != end) return false;
  for (const glm::uvec3& t : out.triangles)
    if (t.x >= counts[0] || t.y >= counts[0] || t.z >= counts[0]) return false;
  return true;
}

}  // namespace caustica
