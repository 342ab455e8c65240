#pragma once
// Options of the live mode (`caustica live`, `caustica view --method beams`): the ray grid and
// its splat (caustica/live/live_frame.h).
#include <string>

#include <CLI/CLI.hpp>

#include "caustica/baker/scene.h"
#include "caustica/live/live_frame.h"

namespace caustica::cli {

struct LiveChoice {
  std::string device = "cpu", splat = "flux", non_beams = "ghosts";
  CLI::Option* non_beams_option = nullptr;  // whether --non-beams was given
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
    non_beams_option = app.add_option("--non-beams", non_beams,
                                      "ray-grid triangles whose rays leave on different paths: each path's share as a ghost beam of "
                                      "its rays and their extrapolation (ghosts, the default: no line of points along silhouettes), "
                                      "their rays as photons (the Vulkan receiver splat's only way), or dropped, as point "
                                      "evaluations see them")
                           ->check(CLI::IsMember({"photons", "ghosts", "dropped"}));
  }
  live::LiveSettings settings(const SceneDesc& scene) const {
    live::LiveSettings s;
    s.rays = rays;
    s.splat = splat == "vertex" ? live::Splat::Vertex : live::Splat::Flux;
    s.epsilon = epsilon;
    s.non_beams = non_beams == "dropped" ? NonBeams::Dropped : non_beams == "ghosts" ? NonBeams::Ghosts : NonBeams::Photons;
    s.max_bounces = scene.bake.max_bounces;
    s.fresnel = scene.bake.fresnel;
    return s;
  }
};

}  // namespace caustica::cli
