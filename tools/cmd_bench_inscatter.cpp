// caustica bench inscatter SCENE [--light X,Y,Z] [--camera EX,EY,EZ,TX,TY,TZ,FOV] [--rays M ...] [--res N ...]
//                             [--device cpu vulkan] [--repeats R] [--beam-integral integrated|one-sample] [--medium JSON]
// The live volume-caustic frame (`live --inscatter`: trace the ray grid, integrate every beam along
// the view rays it covers, papers 001 and 002): one JSON line per device (and on Vulkan per beam
// pass, --gpu-pass raster and/or compute), M and resolution, with the median whole-frame time, the
// beams and the beam-pixel integrals (the pixels the beams cover, counted once per beam), so that
// cost can be read against coverage. On Vulkan also the beam pass alone on the device
// (beam_pass_ms), and on the raster line, when the compute pass ran at the same M and resolution
// in the same run, raster_vs_compute (its beam pass over the compute's) and raster_rel_l1 (its
// image against the compute's). Without --camera, a side view of the shaft: the target 2 r_b
// behind the caster's centre along the light, the eye 4 r_b from it across the light, 40 degrees.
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
    std::vector<std::string> gpu_passes{"compute", "raster"};
    int repeats = 3;
    InscatterChoice inscatter;
  };
  auto o = std::make_shared<Options>();
  app.add_option("scene", o->scene, "scene file (JSON) with a medium (or --medium)")->required();
  app.add_option("--light", o->light, "direction towards the light, X,Y,Z (default 0,0,1)");
  app.add_option("--rays", o->rays, "M values (several allowed)")->check(CLI::Range(2, 8192));
  app.add_option("--res", o->res, "image pixels per side (several allowed)")->check(CLI::Range(1, 8192));
  app.add_option("--device", o->devices, "cpu and/or vulkan")->check(CLI::IsMember({"cpu", "vulkan"}));
  CLI::Option* gpu_pass = app.add_option("--gpu-pass", o->gpu_passes, "Vulkan beam passes timed: compute and/or raster")
                              ->check(CLI::IsMember({"compute", "raster"}));
  app.add_option("--repeats", o->repeats, "frames per figure (the median is reported)")->check(CLI::Range(1, 1000));
  app.add_option("--camera", o->inscatter.camera, "EX,EY,EZ,TX,TY,TZ,FOV (default: a side view of the shaft)");
  app.add_option("--medium", o->inscatter.medium, "the medium as JSON, overriding the scene's");
  app.add_option("--beam-integral", o->inscatter.integral, "integrated (paper 002 eq. 4) or one-sample (eq. 5)")
      ->check(CLI::IsMember({"integrated", "one-sample"}));
  return [o, gpu_pass]() {
    if (gpu_pass->count() > 0 && std::find(o->devices.begin(), o->devices.end(), "vulkan") == o->devices.end())
      throw Error("--gpu-pass chooses the Vulkan beam passes timed; --device has no vulkan");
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
          s.non_beams = NonBeams::Ghosts;  // as `live --inscatter` by default
          double compute_ms = -1.0;
          std::vector<glm::vec3> compute_image;
          for (const std::string& pass : device == "cpu" ? std::vector<std::string>{"cpu"} : o->gpu_passes) {
            live::BeamPassStats stats;
            std::vector<double> t, pass_ms;
            std::vector<glm::vec3> image;
            // On Vulkan a frame first, untimed: the pass's pipeline is made on its first use.
            for (int r = device == "cpu" ? 0 : -1; r < o->repeats; ++r) {
              stats = live::BeamPassStats{};
              const auto a = std::chrono::steady_clock::now();
              if (device == "cpu") image = live::renderBeamsCpu(caster, L, camera, medium, s, o->inscatter.beamIntegral(), reach, &stats);
              else
                image = live::renderBeamsVulkan(gpu, caster, L, camera, medium, s, o->inscatter.beamIntegral(), reach, &stats,
                                                pass == "raster" ? live::GpuBeamPass::Raster : live::GpuBeamPass::Compute);
              if (r < 0) continue;
              t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
              pass_ms.push_back(stats.beam_pass_ms);
            }
            std::sort(t.begin(), t.end());
            std::sort(pass_ms.begin(), pass_ms.end());
            const double frame = t[t.size() / 2], beam_pass = pass_ms[pass_ms.size() / 2];
            nlohmann::ordered_json j;
            j["scene"] = o->scene;
            j["device"] = device == "cpu" ? "cpu" : "vulkan:" + gpu.deviceName();
            if (device != "cpu") j["beam_pass"] = pass;
            j["rays"] = m;
            j["res"] = res;
            j["beam_integral"] = o->inscatter.integral;
            j["frame_s"] = frame;
            j["frames_per_s"] = 1.0 / frame;
            if (device != "cpu") j["beam_pass_ms"] = beam_pass;
            if (pass == "compute") compute_ms = beam_pass, compute_image = image;
            if (pass == "raster" && compute_ms > 0.0) {
              double diff = 0.0, sum = 0.0;
              for (std::size_t p = 0; p < image.size() && p < compute_image.size(); ++p)
                for (int c = 0; c < 3; ++c) diff += std::fabs(image[p][c] - compute_image[p][c]), sum += std::fabs(compute_image[p][c]);
              j["raster_vs_compute"] = beam_pass / compute_ms;
              j["raster_rel_l1"] = sum > 0.0 ? diff / sum : 0.0;
            }
            j["beams"] = stats.beams;
            // (The Vulkan passes do not count their beam-pixel pairs: null there.)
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
    }
    return 0;
  };
}

}  // namespace caustica::cli
