#pragma once
// What a bake is set to, in one line: so that a bake from defaults (a glTF file without a scene
// file) says what it chose.
#include <cstdint>
#include <string>
#include <vector>

#include "caustica/baker/gltf_scene.h"
#include "caustica/baker/scene.h"

namespace caustica::cli {

// "grid 96^3 half, radius 3 r_b; light level 2: 42 light samples; 1000000 photons a sample, ..."
[[nodiscard]] std::string bakeSettingsLine(const SceneDesc& scene, std::size_t light_samples, std::uint64_t photons);

// Where `caustica bake MODEL.glb -o OUT` writes each caster's asset: OUT itself for one caster
// unless OUT is a folder (or ends in '/'); for several, OUT is a folder and
// each asset is OUT/LABEL.caustic, the node's label made a file name (characters other than
// letters, digits, '-', '_' and '.' become '_'; "#N" becomes "node-N"; a name met twice gets
// "-N"). Throws Error for several casters and an OUT that names a .caustic file.
[[nodiscard]] std::vector<std::string> gltfAssetPaths(const std::string& model, const std::vector<const GltfNode*>& casters,
                                                      const std::string& out);

}  // namespace caustica::cli
