#pragma once
// The glTF 2 files of Debian's assimp-testmodels (real files, broken ones included), in a fixed
// order; empty when the package is not installed (the caller skips).
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace caustica::testing {

inline std::vector<std::string> assimpGltf2Models() {
  const std::filesystem::path root = "/usr/share/assimp/models/glTF2";
  std::vector<std::string> out;
  if (!std::filesystem::is_directory(root)) return out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".gltf" || ext == ".glb") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace caustica::testing
