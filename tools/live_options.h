#pragma once
// Options of the live mode (`caustica live`, `caustica view --method beams`): the ray grid and
// its splat (caustica/live/live_frame.h).
#include <string>

#include <CLI/CLI.hpp>

#include "caustica/baker/scene.h"
#include "caustica/live/live_frame.h"

namespace caustica::cli {

struct LiveChoice {
  std::string device = "cpu", splat = "flux", non_beams = "photons";
  float epsilon = 1e-3f;
  int rays = 256;
  // Registers --rays, --device, --splat, --epsilon and --non-beams.
  void add(CLI::App& app) {
    app.add_option("--rays", rays, "rays per side of the light grid (M)")->check(CLI::Range(2, 8192));
    app.add_option("--device", device, "cpu or vulkan")->check(CLI::IsMember({"cpu", "vulkan"}));
    app.add_option("--splat", splat, "vertex (interpolated intensity) or flux (energy-conserving)")
        ->check(CLI::IsMember({"vertex", "flux"}));
    app.add_option("--epsilon", epsilon, "bound of the vertex splat's singularity, relative to delta^2")
        ->check(CLI::PositiveNumber);
    app.add_option("--non-beams", non_beams,
                   "CPU: ray-grid triangles whose rays leave on different paths go down as photons (default) or are dropped, "
                   "as point evaluations see them")
        ->check(CLI::IsMember({"photons", "dropped"}));
  }
  live::LiveSettings settings(const SceneDesc& scene) const {
    live::LiveSettings s;
    s.rays = rays;
    s.splat = splat == "vertex" ? live::Splat::Vertex : live::Splat::Flux;
    s.epsilon = epsilon;
    s.non_beams = non_beams == "dropped" ? NonBeams::Dropped : NonBeams::Photons;
    s.max_bounces = scene.bake.max_bounces;
    s.fresnel = scene.bake.fresnel;
    return s;
  }
};

}  // namespace caustica::cli
