// Mesh import through assimp.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cmath>
#include <filesystem>

#include "caustica/baker/caster_geometry.h"
#include "caustica/baker/input_error.h"

namespace caustica {

TriangleMesh loadMesh(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError("mesh file '" + path + "' not found");
  Assimp::Importer importer;
  // Points and lines are dropped; node transforms are baked into the vertices.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) throw InputError("cannot read mesh '" + path + "': " + importer.GetErrorString());

  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = std::uint32_t(mesh.positions.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw InputError("mesh '" + path + "' has a non-finite vertex (NaN or Inf)");
      mesh.positions.emplace_back(p.x, p.y, p.z);
      glm::vec3 n(0.0f);
      if (am->mNormals != nullptr) n = glm::vec3(am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z);
      mesh.normals.push_back(n);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
    }
  }
  if (mesh.triangles.empty()) throw InputError("mesh '" + path + "' has no triangles");
  return mesh;
}

}  // namespace caustica
