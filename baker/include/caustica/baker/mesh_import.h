#pragma once
// Mesh files as they come: read by assimp (OBJ, PLY, STL, glTF/GLB, OFF, ...), triangulated,
// nothing repaired yet (mesh_topology.h checks and repairs, shading_normals.h sets normals).
//
// Isolation. Debian's assimp keeps its internal assertions (ai_assert -> abort()) and some
// malformed files reach them; others announce billions of vertices and make it allocate without
// end. By default the import therefore runs in a separate importer executable, `caustica-import`,
// started with posix_spawn (never fork(): a host such as an editor plugin may be multithreaded).
// The importer (a lean executable: this file's import and assimp) limits its own address space
// (setrlimit RLIMIT_AS, ImportLimits::memory_bytes) and writes the triangles to a pipe; this side reads with a wall-clock deadline
// (ImportLimits::seconds) and kills it past that. A crash, a full address space or the deadline
// each become one Error naming the file. ImportLimits::in_process imports here instead (no
// protection against an abort), for hosts that cannot ship the executable.
//
// Where the importer is: $CAUSTICA_IMPORTER if set, else `caustica-import` beside the running
// executable, else the one this build made (CAUSTICA_IMPORTER_BUILD_PATH).
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/scene.h"

namespace caustica {

// What the file holds, triangulated: positions, the file's normals (one per position, zero where
// the file has none) and the faces that survived. Faces dropped here are counted, not hidden.
struct RawMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;    // empty when the file has no normals at all
  std::vector<glm::uvec3> triangles;
  std::uint64_t dropped_faces = 0;   // points, lines, indices past the vertices (a non-finite vertex is an error)
  std::vector<std::string> warnings; // the importer's own warnings and errors (distinct, at most 16):
                                     // faces it dropped itself, such as glTF indices out of range
};

// Imports `path` (or its `part`) as ImportLimits says (isolated by default). Throws Error
// (Kind::Input for a file that is missing, unreadable or has no triangles, or a part that does not
// match; Kind::Limit for the memory or time limit).
[[nodiscard]] RawMesh importMesh(const std::string& path, const ImportLimits& limits = {}, const MeshPart& part = {});

// The import itself, in this process (what the importer executable runs). Throws Error.
[[nodiscard]] RawMesh importMeshInProcess(const std::string& path, const MeshPart& part = {});

// A part as the importer's command-line argument ("FIRST,COUNT,FILE_MESHES[,V0,V1,...]") and back.
[[nodiscard]] std::string encodeMeshPart(const MeshPart& part);
[[nodiscard]] bool decodeMeshPart(const std::string& text, MeshPart& out);

// The importer's message on its standard output: "CAUSMSH1", u64 positions, normals, triangles,
// dropped faces, warnings, then the arrays (little-endian floats and u32 indices, the host's
// layout), then each warning as a u32 length and its bytes.
void encodeRawMesh(const RawMesh& mesh, std::string& out);
[[nodiscard]] bool decodeRawMesh(const std::string& bytes, RawMesh& out);

// Exit codes of `caustica-import` (besides 0).
inline constexpr int kImportExitInput = 2;   // the file is not a usable mesh (message on stderr)
inline constexpr int kImportExitMemory = 3;  // the address-space limit was hit

// The importer executable this process would start (empty when none is found).
[[nodiscard]] std::string findImporter();

}  // namespace caustica
