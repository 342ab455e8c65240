#pragma once
// --method (or another name) and --normal for the runtime lookup.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "caustica/receiver_plane.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_light_map.h"
#include "caustica/wavefront_mesh_light_map.h"

namespace caustica::cli {

struct LookupChoice {
  std::string method = "rotated", normal = "direction", wave_blend = "cross-fade";
  // `method_flag`: the option's name (view's --method chooses where the caustic comes from).
  void add(CLI::App& app, const std::string& method_flag = "--method") {
    app.add_option(method_flag, method, "light-sample blending: nearest, blend or rotated")
        ->check(CLI::IsMember({"nearest", "blend", "rotated"}));
    app.add_option("--normal", normal, "receiver normal handling: cosine or direction")
        ->check(CLI::IsMember({"cosine", "direction"}));
  }
  // Wavefront assets' exact maps (render, view): how the samples' beams combine.
  void addWaveBlend(CLI::App& app) {
    app.add_option("--wave-blend", wave_blend,
                   "wavefront assets: cross-fade (each sample's own beams, as lookups) or per-ray (rays blended where the "
                   "samples agree on the path)")
        ->check(CLI::IsMember({"cross-fade", "per-ray"}));
  }
  [[nodiscard]] LookupOptions options() const {
    LookupOptions o;
    o.method = method == "nearest" ? LookupMethod::Nearest : method == "blend" ? LookupMethod::Blend : LookupMethod::Rotated;
    o.normal = normal == "cosine" ? NormalMode::Cosine : NormalMode::Direction;
    o.wave_blend = wave_blend == "per-ray" ? WaveBlend::PerRay : WaveBlend::CrossFade;
    return o;
  }
};

// Error for an invalid frame, saying why (a corrupted light sample, a non-uniform pose, no light
// direction); a warning on stderr when its light direction was clamped to the light domain.
void checkFrame(const CausticFrame& frame);

// A wavefront asset's exact mean of lookup() over every pixel of `plane` (world space; the frame
// holds the pose): the runtime's light map (wavefront_light_map.h), its steps on TBB's threads
// (the same bits for any thread count); pixels whose centre lies beyond the asset's reach are
// zero, as lookups there are.
// With frame.options.wave_blend PerRay the samples are blended per ray (frameBlendedBeams);
// `fell_back` (may be null) gets the share of the flux that was cross-faded.
[[nodiscard]] std::vector<glm::vec3> exactWavefrontMeans(const CausticAsset& asset, const CausticFrame& frame,
                                                         const ReceiverPlane& plane, double* fell_back = nullptr);
// The same with `map` kept from frame to frame, as an engine keeps it (its buffers reused).
[[nodiscard]] std::vector<glm::vec3> exactWavefrontMeans(WavefrontLightMap& map, const CausticAsset& asset, const CausticFrame& frame,
                                                         const ReceiverPlane& plane);
// The same on a UV-mapped receiver mesh (wavefront_mesh_light_map.h): a res x res texture.
[[nodiscard]] std::vector<glm::vec3> exactWavefrontMeshMeans(const CausticAsset& asset, const CausticFrame& frame, const ReceiverMesh& mesh,
                                                             int res);

// How the tools open assets: memory-mapped, each light sample's checksum verified on its first
// use, so that rendering one light direction of a large asset reads only the samples it blends.
[[nodiscard]] inline OpenOptions toolOpenOptions() {
  OpenOptions o;
  o.verify = PayloadVerification::OnFirstUse;
  return o;
}

}  // namespace caustica::cli
