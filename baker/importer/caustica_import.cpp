// caustica-import [--memory-limit BYTES] [--part FIRST,COUNT,FILE_MESHES[,VERTICES...]] -- MESH
// The mesh importer process (baker/include/caustica/baker/mesh_import.h): limits its own address
// space, imports MESH with assimp and writes it to standard output in the wire format of
// encodeRawMesh(). Exit 0 with the mesh; kImportExitInput with a one-line reason on standard
// error; kImportExitMemory when the limit was hit. A crash (an assimp assertion) is seen by the
// parent as a signal.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

#include "caustica/baker/error.h"
#include "caustica/baker/mesh_import.h"

namespace {

bool writeAll(const std::string& bytes) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(1, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n, left -= std::size_t(n);
  }
  return true;
}

bool outOfMemory(const char* what) {
  return std::strstr(what, "bad_alloc") != nullptr || std::strstr(what, "out of memory") != nullptr ||
         std::strstr(what, "Out of memory") != nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  unsigned long long limit = 0;
  const char* path = nullptr;
  caustica::MeshPart part;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--memory-limit") == 0 && i + 1 < argc) {
      char* end = nullptr;
      limit = std::strtoull(argv[++i], &end, 10);
      if (end == argv[i] || *end != '\0') return std::fprintf(stderr, "caustica-import: bad --memory-limit\n"), caustica::kImportExitInput;
    } else if (std::strcmp(argv[i], "--part") == 0 && i + 1 < argc) {
      if (!caustica::decodeMeshPart(argv[++i], part)) return std::fprintf(stderr, "caustica-import: bad --part\n"), caustica::kImportExitInput;
    } else if (std::strcmp(argv[i], "--") == 0 && i + 1 < argc) {
      path = argv[++i];
    }
  }
  if (path == nullptr) return std::fprintf(stderr, "usage: caustica-import [--memory-limit BYTES] [--part FIRST,COUNT,FILE_MESHES[,VERTICES...]] -- MESH\n"), caustica::kImportExitInput;
  // The address-space limit: a runaway allocation fails here (std::bad_alloc) instead of eating
  // the machine. (This executable is never built with AddressSanitizer: baker/CMakeLists.txt.)
  if (limit > 0) {
    const rlimit as{rlim_t(limit), rlim_t(limit)};
    if (::setrlimit(RLIMIT_AS, &as) != 0) return std::fprintf(stderr, "caustica-import: cannot set the memory limit\n"), caustica::kImportExitInput;
  }
  const rlimit no_core{0, 0};
  (void)::setrlimit(RLIMIT_CORE, &no_core);  // a crash on a malformed file leaves no core file
  try {
    const caustica::RawMesh mesh = caustica::importMeshInProcess(path, part);
    std::string bytes;
    caustica::encodeRawMesh(mesh, bytes);
    return writeAll(bytes) ? 0 : caustica::kImportExitInput;
  } catch (const std::bad_alloc&) {
    return caustica::kImportExitMemory;
  } catch (const caustica::Error& e) {
    if (outOfMemory(e.what())) return caustica::kImportExitMemory;
    std::fprintf(stderr, "%s\n", e.what());
    return caustica::kImportExitInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mesh '%s': %s\n", path, e.what());
    return outOfMemory(e.what()) ? caustica::kImportExitMemory : caustica::kImportExitInput;
  }
}
