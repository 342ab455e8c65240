#pragma once
// The meshes of a file that make a caster (mesh_import.h imports them).
#include <cstdint>
#include <vector>

namespace caustica {

// Which of a file's meshes to import. By default all of them, placed by the file's node
// transforms (assimp's PreTransformVertices). A part is the meshes [first, first + count) of the
// file's list as assimp numbers them (glTF: one per primitive, meshes and their primitives in the
// file's order) in their own coordinates, unplaced: a glTF node's mesh, which gltf_scene.h places.
// So that a part is surely the one meant, the file's mesh count and each part mesh's vertex count,
// as the caller read them from the file (0: not known), must be what assimp made.
struct MeshPart {
  std::uint32_t first = 0, count = 0;   // count 0: the whole file
  std::uint32_t file_meshes = 0;        // assimp's meshes in the file
  std::vector<std::uint64_t> vertices;  // per part mesh (empty, or count values)
  [[nodiscard]] bool whole() const noexcept { return count == 0; }
};

}  // namespace caustica
