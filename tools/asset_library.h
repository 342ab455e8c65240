#pragma once
// A library of caustic assets (`caustica bake-all`, docs/DESIGN.md "Sharded bakes"): which scene
// bakes into which asset in how many shards, and which assets are out of date, as a build system
// decides it. An asset is up to date when its stamp (ASSET.stamp, written after its bake or merge)
// names this tool version and the hash of its inputs (the scene file as canonical JSON and the
// mesh file it names, byte for byte; for a glTF caster also its buffer files and the node), and
// the asset beside it carries the scene hash the stamp recorded.
#include <cstdint>
#include <string>
#include <vector>

namespace caustica::cli {

struct LibraryEntry {
  std::string scene, output;  // absolute paths
  std::uint32_t shards = 1;   // 0: the command line's --shards
  std::string node;           // a glTF file's node (scene names the .gltf / .glb), baked with kGltfBakeDefaults
};

// LIBRARY.json: {"assets": [{"scene": "a.json", "output": "a.caustic", "shards": 4},
// {"scene": "m.glb", "node": "Vase", "output": "vase.caustic"}, ...]}, paths relative to its
// folder; a folder: its *.json files that are scenes (a "caster" key), each baked to `out_dir`
// (default: the folder) as NAME.caustic; a scene file: that one scene; a glTF file: each of its
// casters, to `out_dir` (default: its folder) as LABEL.caustic (bake_settings.h's
// gltfAssetPaths). Throws Error.
[[nodiscard]] std::vector<LibraryEntry> loadLibrary(const std::string& path, const std::string& out_dir);

// "caustica VERSION format N": what a stamp records of the tool.
[[nodiscard]] std::string toolVersion();

// The hash of what the asset is made from (hex): the scene as canonical JSON and its mesh file (a
// glTF file's bytes, buffer files and node).
[[nodiscard]] std::string inputsHash(const LibraryEntry& entry);

// Writes ASSET.stamp for the asset now at `asset` (its header's scene hash) made from `inputs`.
void writeStamp(const std::string& asset, const std::string& inputs);

// Whether `asset` is up to date for `inputs`; `why` (may be null) says what is not.
[[nodiscard]] bool upToDate(const std::string& asset, const std::string& inputs, std::string* why = nullptr);

// The shard files of an asset baked in n shards: ASSET.shard-I-of-N, I = 1..n.
[[nodiscard]] std::string shardPath(const std::string& asset, std::uint32_t i, std::uint32_t n);

}  // namespace caustica::cli
