// Mesh import through assimp, isolated in a child process.
//
// Debian's assimp keeps its internal assertions (ai_assert -> abort()) and some malformed files
// reach them (an OFF file that announces more faces than it holds trips TriangulateProcess's),
// which would kill the whole bake. On POSIX systems the import runs in a forked child that
// sends the mesh back through a pipe; a child that dies by a signal becomes an InputError that
// names the file and the importer's last words. The child only runs assimp and _exit()s.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/wait.h>
#include <unistd.h>
#define CAUSTICA_ISOLATED_IMPORT 1
#endif

#include "caustica/baker/caster_geometry.h"
#include "caustica/baker/input_error.h"

namespace caustica {
namespace {

// The import itself, in whichever process runs it. Throws InputError.
TriangleMesh importMesh(const std::string& path) {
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
      // Never index past the vertices, whatever an importer lets through.
      for (unsigned k = 0; k < 3; ++k)
        if (face.mIndices[k] >= am->mNumVertices)
          throw InputError("mesh '" + path + "' has a face with vertex index " + std::to_string(face.mIndices[k]) +
                           " of " + std::to_string(am->mNumVertices) + " vertices");
      mesh.triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
    }
  }
  if (mesh.triangles.empty()) throw InputError("mesh '" + path + "' has no triangles");
  return mesh;
}

#ifdef CAUSTICA_ISOLATED_IMPORT

bool writeAll(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n, size -= std::size_t(n);
  }
  return true;
}

// The child's message: u8 status (0 mesh, 1 error), then the error text or three arrays, each
// a u64 count and its elements.
void sendMesh(int fd, const std::string& path) {
  std::uint8_t status = 0;
  try {
    const TriangleMesh mesh = importMesh(path);
    const std::uint64_t counts[3] = {mesh.positions.size(), mesh.normals.size(), mesh.triangles.size()};
    (void)(writeAll(fd, &status, 1) && writeAll(fd, counts, sizeof counts) &&
           writeAll(fd, mesh.positions.data(), counts[0] * sizeof(glm::vec3)) &&
           writeAll(fd, mesh.normals.data(), counts[1] * sizeof(glm::vec3)) &&
           writeAll(fd, mesh.triangles.data(), counts[2] * sizeof(glm::uvec3)));
  } catch (const std::exception& e) {
    status = 1;
    (void)(writeAll(fd, &status, 1) && writeAll(fd, e.what(), std::strlen(e.what())));
  }
}

TriangleMesh importIsolated(const std::string& path) {
  int fds[2];
  if (::pipe(fds) != 0) return importMesh(path);  // no pipe: import in-process
  std::FILE* err = std::tmpfile();                // the importer's stderr, for the message
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]), ::close(fds[1]);
    if (err) std::fclose(err);
    return importMesh(path);
  }
  if (pid == 0) {  // child: import, send, leave without running the parent's atexit handlers
    ::close(fds[0]);
    if (err) ::dup2(fileno(err), STDERR_FILENO);
    sendMesh(fds[1], path);
    ::close(fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string bytes;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buf, std::size_t(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::string last_words;
  if (err) {
    std::rewind(err);
    char line[512];
    while (std::fgets(line, sizeof line, err))
      if (line[0] != '\n') last_words = line;
    std::fclose(err);
    while (!last_words.empty() && (last_words.back() == '\n' || last_words.back() == '\r')) last_words.pop_back();
  }
  if (WIFSIGNALED(status))
    throw InputError("mesh '" + path + "' crashed the importer (assimp, signal " + std::to_string(WTERMSIG(status)) +
                     (WTERMSIG(status) == SIGABRT ? ", an internal assertion on a malformed file" : "") + ")" +
                     (last_words.empty() ? std::string() : ": " + last_words));

  // Unpack what the child sent.
  auto fail = [&] { return InputError("mesh '" + path + "': the importer process ended without a result"); };
  if (bytes.empty()) throw fail();
  if (bytes[0] == 1) throw InputError(bytes.substr(1));
  std::uint64_t counts[3];
  if (bytes.size() < 1 + sizeof counts) throw fail();
  std::memcpy(counts, bytes.data() + 1, sizeof counts);
  const std::uint64_t need = 1 + sizeof counts + (counts[0] + counts[1]) * sizeof(glm::vec3) + counts[2] * sizeof(glm::uvec3);
  if (counts[0] > bytes.size() || counts[1] > bytes.size() || counts[2] > bytes.size() || bytes.size() != need) throw fail();
  TriangleMesh mesh;
  mesh.positions.resize(counts[0]);
  mesh.normals.resize(counts[1]);
  mesh.triangles.resize(counts[2]);
  const char* p = bytes.data() + 1 + sizeof counts;
  std::memcpy(mesh.positions.data(), p, counts[0] * sizeof(glm::vec3));
  p += counts[0] * sizeof(glm::vec3);
  std::memcpy(mesh.normals.data(), p, counts[1] * sizeof(glm::vec3));
  p += counts[1] * sizeof(glm::vec3);
  std::memcpy(mesh.triangles.data(), p, counts[2] * sizeof(glm::uvec3));
  return mesh;
}

#endif

}  // namespace

TriangleMesh loadMesh(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError("mesh file '" + path + "' not found");
#ifdef CAUSTICA_ISOLATED_IMPORT
  return importIsolated(path);
#else
  return importMesh(path);
#endif
}

}  // namespace caustica
