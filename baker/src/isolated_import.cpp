// Mesh import in a separate importer process (mesh_import.h): posix_spawn, a memory limit the
// importer sets on itself, a wall-clock deadline here.
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#define CAUSTICA_SPAWN_IMPORT 1
extern char** environ;
#endif

#include "caustica/baker/error.h"
#include "caustica/baker/mesh_import.h"

namespace caustica {

std::string findImporter() {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (const char* env = std::getenv("CAUSTICA_IMPORTER"); env != nullptr && *env != '\0') return env;
#if defined(__linux__)
  // Beside the running executable: where an installed tool or a host application ships it.
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = self.parent_path() / "caustica-import";
    if (fs::is_regular_file(beside, ec)) return beside.string();
  }
#endif
#ifdef CAUSTICA_IMPORTER_BUILD_PATH
  if (fs::is_regular_file(CAUSTICA_IMPORTER_BUILD_PATH, ec)) return CAUSTICA_IMPORTER_BUILD_PATH;
#endif
  return {};
}

#ifdef CAUSTICA_SPAWN_IMPORT
namespace {

// Closes what it holds on every path out of importIsolated().
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
  void reset() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

// The last non-empty line of the importer's standard error: its one-line reason.
std::string lastLine(const std::string& text) {
  std::size_t end = text.find_last_not_of("\r\n \t");
  if (end == std::string::npos) return {};
  const std::size_t begin = text.find_last_of('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1, end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

std::string gib(std::uint64_t bytes) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3g GiB", double(bytes) / double(1ull << 30));
  return s;
}

RawMesh importIsolated(const std::string& path, const ImportLimits& limits, const MeshPart& part, const std::string& importer) {
  // 1. Pipes for the mesh (stdout) and the importer's messages (stderr), close-on-exec here;
  //    the child gets them as its descriptors 1 and 2.
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) throw Error("mesh '" + path + "': cannot create a pipe for the importer", Error::Kind::Io);
  Fd out_r{out_pipe[0]}, out_w{out_pipe[1]};
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) throw Error("mesh '" + path + "': cannot create a pipe for the importer", Error::Kind::Io);
  Fd err_r{err_pipe[0]}, err_w{err_pipe[1]};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_w.fd, 1);
  posix_spawn_file_actions_adddup2(&actions, err_w.fd, 2);
  // 2. Default signal dispositions and an empty mask in the child, whatever the host set.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  const std::string memory = std::to_string(limits.memory_bytes);
  const std::string part_arg = encodeMeshPart(part);
  const char* argv[] = {importer.c_str(), "--memory-limit", memory.c_str(), "--part", part_arg.c_str(), "--", path.c_str(), nullptr};
  pid_t pid = -1;
  const int spawned = ::posix_spawn(&pid, importer.c_str(), &actions, &attr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (spawned != 0)
    throw Error("cannot start the mesh importer '" + importer + "': " + std::strerror(spawned), Error::Kind::Io);
  out_w.reset(), err_w.reset();

  // 3. Read both pipes until they close or the deadline passes.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limits.seconds);
  std::string bytes, messages;
  char buf[1 << 16];
  bool timed_out = false;
  while (out_r.fd >= 0 || err_r.fd >= 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd fds[2] = {{out_r.fd, POLLIN, 0}, {err_r.fd, POLLIN, 0}};
    const int ready = ::poll(fds, 2, int(std::min<long long>(left, 1000)));
    if (ready < 0 && errno != EINTR) break;
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[k].fd, buf, sizeof buf);
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (n <= 0) {
        (k == 0 ? out_r : err_r).reset();
        continue;
      }
      (k == 0 ? bytes : messages).append(buf, std::size_t(n));
      if (messages.size() > (1u << 20)) messages.erase(0, messages.size() - (1u << 16));  // keep the tail
    }
  }
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }

  // 4. What became of it.
  const std::string why = lastLine(messages);
  if (timed_out) {
    char s[64];
    std::snprintf(s, sizeof s, "%g s", limits.seconds);
    throw Error("mesh '" + path + "': the importer took longer than " + s +
                    " and was stopped (raise caster.import.seconds or --import-seconds for a file this large)",
                Error::Kind::Limit);
  }
  if (WIFSIGNALED(status))
    throw Error("mesh '" + path + "' crashed the importer (assimp, signal " + std::to_string(WTERMSIG(status)) +
                (WTERMSIG(status) == SIGABRT ? ", an internal assertion on a malformed file" : "") + ")" +
                (why.empty() ? std::string() : ": " + why));
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == kImportExitMemory)
    throw Error("mesh '" + path + "' needs more than " + gib(limits.memory_bytes) +
                    " of memory to import (raise caster.import.memory_gib or --import-memory-gib if the file is sound)",
                Error::Kind::Limit);
  if (code != 0)
    throw Error(why.empty() ? "mesh '" + path + "': the importer failed (exit code " + std::to_string(code) + ")" : why);
  RawMesh mesh;
  if (!decodeRawMesh(bytes, mesh)) throw Error("mesh '" + path + "': the importer's answer is incomplete", Error::Kind::Io);
  return mesh;
}

}  // namespace
#endif

RawMesh importMesh(const std::string& path, const ImportLimits& limits, const MeshPart& part) {
  if (!std::filesystem::is_regular_file(path)) throw Error("mesh file '" + path + "' not found");
#ifdef CAUSTICA_SPAWN_IMPORT
  if (!limits.in_process) {
    const std::string importer = findImporter();
    if (importer.empty())
      throw Error("mesh '" + path + "': the importer executable 'caustica-import' was not found (set CAUSTICA_IMPORTER, "
                  "ship it beside this program, or set caster.import.isolation to \"in_process\")", Error::Kind::Io);
    return importIsolated(path, limits, part, importer);
  }
#endif
  return importMeshInProcess(path, part);
}

}  // namespace caustica
