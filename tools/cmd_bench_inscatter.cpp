// caustica bench inscatter SCENE [--light X,Y,Z] [--camera EX,EY,EZ,TX,TY,TZ,FOV] [--rays M ...] [--res N ...]
//                             [--device cpu vulkan] [--repeats R] [--beam-integral integrated|one-sample] [--medium JSON]
// The live volume-caustic frame (`live --inscatter`: trace the ray grid, integrate every beam along
// the view rays it covers, papers 001 and 002): one JSON line per device, M and resolution, with the
// median whole-frame time, the beams and the beam-pixel integrals (the pixels the beams cover,
// counted once per beam), so that cost can be read against coverage. Without --camera, a side view
// of the shaft: the target 2 r_b behind the caster's centre along the light, the eye 4 r_b from it
// across the light, 40 degrees.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "caustica/baker/caster.h"
#include "caustica/baker/error.h"
#include "caustica/live/beam_pass.h"
#include "caustica/live/vulkan_live.h"
#include "commands.h"
#include "inscatter_options.h"
#include "receiver_options.h"

namespace caustica::cli {

Run addBenchInscatter(CLI::App& app) {
  struct Options {
    std::string scene, light = "0,0,1";
    std::vector<int> rays{128, 256};
    std::vector<int> res{128};
    std::vector<std::string> devices{"cpu", "vulkan"};
    int repeats = 3;
    InscatterChoice inscatter;
  };
  auto o = std::make_shared<Options>();
  app.add_option("scene", o->scene, "scene file (JSON) with a medium (or --medium)")->required();
  app.add_option("--light", o->light, "direction towards the light, X,Y,Z (default 0,0,1)");
  app.add_option("--rays", o->rays, "M values (several allowed)")->check(CLI::Range(2, 8192));
  app.add_option("--res", o->res, "image pixels per side (several allowed)")->check(CLI::Range(1, 8192));
  app.add_option("--device", o->devices, "cpu and/or vulkan")->check(CLI::IsMember({"cpu", "vulkan"}));
  app.add_option("--repeats", o->repeats, "frames per figure (the median is reported)")->check(CLI::Range(1, 1000));
  app.add_option("--camera", o->inscatter.camera, "EX,EY,EZ,TX,TY,TZ,FOV (default: a side view of the shaft)");
  app.add_option("--medium", o->inscatter.medium, "the medium as JSON, overriding the scene's");
  app.add_option("--beam-integral", o->inscatter.integral, "integrated (paper 002 eq. 4) or one-sample (eq. 5)")
      ->check(CLI::IsMember({"integrated", "one-sample"}));
  return [o]() {
    const SceneDesc scene = loadScene(o->scene);
    const Medium medium = o->inscatter.resolve(&scene);
    const Caster caster(scene.caster);
    const CasterGeometry& g = caster.geometry();
    const std::vector<float> lv = parseNumbers(o->light, 3, "--light");
    const glm::vec3 L = glm::normalize(glm::vec3(lv[0], lv[1], lv[2]));
    if (o->inscatter.camera.empty()) {
      // A side view: across the light, aimed into the shaft behind the caster.
      const glm::vec3 across = glm::normalize(glm::cross(L, std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0)));
      const glm::vec3 target = g.bound_centre - 2.0f * g.bound_radius * L, eye = target + 4.0f * g.bound_radius * across;
      char buf[256];
      std::snprintf(buf, sizeof buf, "%g,%g,%g,%g,%g,%g,40", double(eye.x), double(eye.y), double(eye.z), double(target.x),
                    double(target.y), double(target.z));
      o->inscatter.camera = buf;
    }
    const float reach = 6.0f * g.bound_radius;
    for (const std::string& device : o->devices) {
      live::VulkanLive gpu;
      if (device == "vulkan") {
        try {
          if (g.free_form) gpu.initCompute();
          else gpu.init(caster);
        } catch (const Error& e) {
          if (e.kind() != Error::Kind::Device) throw;
          std::fprintf(stderr, "bench inscatter: no Vulkan device (%s); skipped\n", e.what());
          continue;
        }
      }
      for (int m : o->rays)
        for (int res : o->res) {
          const PinholeCamera camera = o->inscatter.pinhole(res);
          live::LiveSettings s;
          s.rays = m;
          s.max_bounces = scene.bake.max_bounces;
          s.fresnel = scene.bake.fresnel;
          live::BeamPassStats stats;
          std::vector<double> t;
          for (int r = 0; r < o->repeats; ++r) {
            stats = live::BeamPassStats{};
            const auto a = std::chrono::steady_clock::now();
            if (device == "cpu") (void)live::renderBeamsCpu(caster, L, camera, medium, s, o->inscatter.beamIntegral(), reach, &stats);
            else (void)live::renderBeamsVulkan(gpu, caster, L, camera, medium, s, o->inscatter.beamIntegral(), reach, &stats);
            t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
          }
          std::sort(t.begin(), t.end());
          const double frame = t[t.size() / 2];
          nlohmann::ordered_json j;
          j["scene"] = o->scene;
          j["device"] = device == "cpu" ? "cpu" : "vulkan:" + gpu.deviceName();
          j["rays"] = m;
          j["res"] = res;
          j["beam_integral"] = o->inscatter.integral;
          j["frame_s"] = frame;
          j["frames_per_s"] = 1.0 / frame;
          j["beams"] = stats.beams;
          // (The Vulkan pass does not count its beam-pixel pairs: null there.)
          const bool counted = device == "cpu";
          j["beam_pixel_integrals"] = counted ? nlohmann::ordered_json(stats.evaluations) : nlohmann::ordered_json();
          j["pixels_per_beam"] = counted && stats.beams > 0 ? nlohmann::ordered_json(double(stats.evaluations) / double(stats.beams))
                                                            : nlohmann::ordered_json();
          j["photon_points"] = stats.photon_points;
          j["camera"] = o->inscatter.camera;
          std::printf("%s\n", j.dump().c_str());
          std::fflush(stdout);
        }
    }
    return 0;
  };
}

}  // namespace caustica::cli
