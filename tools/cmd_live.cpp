// caustica live SCENE.json --light ... --plane ... --up ... --extent ... --res N --rays M
//               [--device cpu|vulkan] [--splat vertex|flux] [--epsilon E] -o OUT
// caustica live SCENE.json --light ... --inscatter --camera ... --res N --rays M [--beam-integral B] [--spp K^2] -o OUT
// caustica bench live SCENE.json --rays M [--device cpu|vulkan]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>

#include "caustica/baker/error.h"
#include "caustica/baker/light_plane.h"
#include "caustica/live/beam_pass.h"
#include "caustica/live/cpu_tracer.h"
#include "caustica/live/vulkan_live.h"
#include "commands.h"
#include "image_io.h"
#include "inscatter_options.h"
#include "live_options.h"
#include "receiver_options.h"
#include "scene_options.h"

namespace caustica::cli {

Run addLive(CLI::App& app) {
  struct Options {
    std::string scene;
    ReceiverOptions receiver;
    LiveChoice live;
    bool points = false;
    SceneOptions scene_options;
    InscatterChoice inscatter;
    float reach = 0.0f;
    double time = NAN;
    std::string gpu_beam_pass = "raster";
  };
  auto o = std::make_shared<Options>();
  app.add_option("scene", o->scene, "scene file (JSON)")->required();
  o->receiver.add(app, true, false, true);
  o->receiver.addSpp(app);
  o->live.add(app);
  o->inscatter.add(app, true);
  addTimeOption(app, o->time);
  app.add_option("--reach", o->reach, "--inscatter: beams followed to this distance from the caster's centre (default 6 r_b)")
      ->check(CLI::PositiveNumber);
  CLI::Option* gpu_beam_pass = app.add_option("--gpu-beam-pass", o->gpu_beam_pass,
                 "--inscatter --device vulkan: the beams drawn (raster, default: the cost of the pixels they cover) or computed "
                 "(compute: every pixel over every beam, the reference); the same sums to float rounding")
      ->check(CLI::IsMember({"raster", "compute"}));
  app.add_flag("--points", o->points,
               "arbitrary receivers instead of the plane: 'px py pz nx ny nz' lines on stdin, 'r g b' lines out (CPU)");
  o->scene_options.add(app);
  return [o, gpu_beam_pass]() {
    if (o->points && o->live.non_beams_option->count() > 0)
      throw Error("--non-beams chooses what a splat does with triangles that are no beam; --points evaluates points, which see beams alone");
    if (o->live.device == "vulkan" && !o->inscatter.on && !o->points) {
      // The Vulkan receiver splat sends the triangles that are no beam down as photons (only).
      if (o->live.non_beams_option->count() > 0 && o->live.non_beams != "photons")
        throw Error("--non-beams " + o->live.non_beams + " is the CPU's splat: the Vulkan splat sends triangles that are no beam down as photons");
      o->live.non_beams = "photons";
    }
    if (gpu_beam_pass->count() > 0 && (!o->inscatter.on || o->live.device != "vulkan"))
      throw Error("--gpu-beam-pass chooses how --inscatter integrates its beams on --device vulkan; it does nothing here");
    SceneDesc scene = o->scene_options.load(o->scene);
    applyTime(scene, o->time);
    const Caster caster(scene.caster);
    if (caster.geometry().isMesh()) warnAboutMesh(scene.caster.mesh_path, caster.geometry().report, scene.caster.material.type);
    const glm::mat4 world_to_object = glm::inverse(o->receiver.objectToWorld());
    // A point light: traced as one (rays from it through the light plane facing it; E / I).
    const CasterGeometry& g = caster.geometry();
    const glm::vec3 S = o->receiver.pointLight() ? glm::vec3(world_to_object * glm::vec4(o->receiver.lightPosition(), 1.0f)) : glm::vec3(0.0f);
    if (o->receiver.pointLight() && !(glm::length(S - g.bound_centre) > kLightPlaneDistance * g.bound_radius))
      throw Error("--light-position must lie outside the caster's light plane (" + std::to_string(kLightPlaneDistance) + " r_b from its centre)");
    if (o->receiver.pointLight() && (o->points || o->live.splat == "vertex"))
      throw Error("--light-position takes the flux splat onto a plane (no --points, no --splat vertex)");
    const glm::vec3 light = o->receiver.pointLight() ? glm::normalize(S - g.bound_centre)
                                                     : glm::normalize(glm::mat3(world_to_object) * o->receiver.lightDirection());
    if (o->inscatter.on) {
      o->receiver.requireOutput();
      if (!o->receiver.pose.empty() || o->receiver.pointLight())
        throw Error("live --inscatter takes the scene as it is: a directional --light, no --pose");
      // --spp k^2: the view rays of a k x k grid in each pixel (the camera at k times the
      // resolution), each k x k block averaged, as `render --inscatter --spp` averages its rays.
      const int k = int(std::lround(std::sqrt(double(o->receiver.spp))));
      if (k * k != o->receiver.spp) throw Error("live --inscatter --spp takes a square number (a k x k grid of view rays in each pixel)");
      const int res = o->receiver.res;
      const PinholeCamera camera = o->inscatter.pinhole(res * k);
      const Medium medium = o->inscatter.resolve(&scene);
      live::BeamPassStats stats;
      const float reach = o->reach > 0.0f ? o->reach : 6.0f * g.bound_radius;
      std::vector<glm::vec3> fine;
      if (o->live.device == "cpu") {
        fine = live::renderBeamsCpu(caster, light, camera, medium, o->live.settings(scene), o->inscatter.beamIntegral(), reach, &stats);
      } else {
        live::VulkanLive gpu;
        if (g.free_form) gpu.initCompute();  // the patch traced by Embree, its beams integrated on the GPU
        else gpu.init(caster);
        fine = live::renderBeamsVulkan(gpu, caster, light, camera, medium, o->live.settings(scene), o->inscatter.beamIntegral(), reach, &stats,
                                       o->gpu_beam_pass == "compute" ? live::GpuBeamPass::Compute : live::GpuBeamPass::Raster);
      }
      Image image;
      image.width = image.height = res;
      image.pixels.assign(std::size_t(res) * std::size_t(res), glm::vec3(0.0f));
      for (int y = 0; y < res * k; ++y)
        for (int x = 0; x < res * k; ++x)
          image.pixels[std::size_t(y / k) * std::size_t(res) + std::size_t(x / k)] += fine[std::size_t(y) * std::size_t(res * k) + std::size_t(x)] / float(k * k);
      writeImage(o->receiver.output, image,
                 {{"source", o->scene}, {"command", "live --inscatter"}, {"device", o->live.device}, {"rays", std::to_string(o->live.rays)},
                  {"beam_integral", o->inscatter.integral}, {"light", o->receiver.light}, {"inscatter", o->inscatter.describe()},
                  {"spp", std::to_string(o->receiver.spp)}});
      const double all = double(stats.beam_flux.x + stats.dropped_flux.x);
      std::fprintf(stderr,
                   "live --inscatter: %zu beams, %zu beam-pixel integrals, %.2f %% of the flux in triangles that are no beam "
                   "(%s; %zu points)\n",
                   stats.beams, stats.evaluations, all > 0.0 ? 100.0 * double(stats.dropped_flux.x) / all : 0.0,
                   o->live.non_beams == "dropped"  ? "dropped"
                   : o->live.non_beams == "ghosts" ? "each path a ghost beam; those without one as photon segments"
                                                   : "their rays as photon segments",
                   stats.photon_points);
      return 0;
    }
    if (o->points) {
      std::vector<glm::vec3> p, n;
      readReceiverPoints(std::cin, p, n);
      for (std::size_t k = 0; k < p.size(); ++k) {
        p[k] = glm::vec3(world_to_object * glm::vec4(p[k], 1.0f));
        n[k] = glm::normalize(glm::mat3(world_to_object) * n[k]);
      }
      const std::vector<glm::vec3> rgb = live::evaluatePointsCpu(caster, light, p, n, o->live.settings(scene));
      for (const glm::vec3& v : rgb) std::printf("%.9g %.9g %.9g\n", v.x, v.y, v.z);
      return 0;
    }
    if (o->receiver.plane.empty() || o->receiver.output.empty() || !(o->receiver.extent > 0.0f))
      throw Error("live needs --plane, --extent and -o (or --points)");
    ReceiverPlane plane = o->receiver.receiver().transformed(world_to_object);
    live::LiveSettings settings = o->live.settings(scene);
    settings.point_light = o->receiver.pointLight();
    settings.light_position = S;
    // --spp k^2: the vertex splat (values at pixel centres) at k times the resolution, then each
    // k x k block averaged: a k x k grid of sub-samples per pixel. The flux splat already gives
    // every pixel its exact mean.
    const int k = int(std::lround(std::sqrt(double(o->receiver.spp))));
    if (o->receiver.spp > 1 && (k * k != o->receiver.spp || o->live.splat != "vertex"))
      throw Error("live --spp takes a square number (k x k sub-pixels) and applies to --splat vertex; the flux splat "
                  "already averages exactly over each pixel");
    const int res = plane.res;
    plane.res = res * k;
    Image image;
    image.width = image.height = res;
    std::vector<glm::vec3> fine;
    if (o->live.device == "cpu") {
      fine = live::renderLiveCpu(caster, light, plane, settings);
    } else {
      live::VulkanLive gpu;
      gpu.init(caster);
      fine = gpu.render(light, plane, settings);
    }
    image.pixels.assign(std::size_t(res) * std::size_t(res), glm::vec3(0.0f));
    // E / I of a point light is per world area (as reference's): an object-space pixel is s^2 smaller.
    const float pose_scale = std::cbrt(std::fabs(glm::determinant(glm::mat3(o->receiver.objectToWorld()))));
    const float unit = o->receiver.pointLight() ? 1.0f / (pose_scale * pose_scale) : 1.0f;
    for (int y = 0; y < res * k; ++y)
      for (int x = 0; x < res * k; ++x)
        image.pixels[std::size_t(y / k) * std::size_t(res) + std::size_t(x / k)] +=
            unit * fine[std::size_t(y) * std::size_t(res * k) + std::size_t(x)] / float(k * k);
    writeImage(o->receiver.output, image,
               {{"source", o->scene}, {"command", "live"}, {"device", o->live.device}, {"splat", o->live.splat},
                {"rays", std::to_string(o->live.rays)}, {"light", o->receiver.describeLight()},
                {"pose", o->receiver.pose.empty() ? "identity" : o->receiver.pose},
                {"receiver", o->receiver.describePlane()}});
    return 0;
  };
}

Run addBenchLive(CLI::App& app) {
  struct Options {
    std::string scene, light = "0.3,0.8,0.5";
    std::vector<int> rays{128, 256, 512};
    std::vector<std::string> devices{"cpu", "vulkan"};
    int res = 256, repeats = 5;
    std::string splat = "flux";
  };
  auto o = std::make_shared<Options>();
  app.add_option("scene", o->scene, "scene file (JSON)")->required();
  app.add_option("--rays", o->rays, "M values (several allowed)");
  app.add_option("--device", o->devices, "cpu and/or vulkan");
  app.add_option("--res", o->res, "receiver pixels per side");
  app.add_option("--repeats", o->repeats, "frames per figure (the median is reported)")->check(CLI::Range(1, 1000));
  app.add_option("--splat", o->splat, "vertex or flux")->check(CLI::IsMember({"vertex", "flux"}));
  return [o]() {
    const SceneDesc scene = loadScene(o->scene);
    const Caster caster(scene.caster);
    const std::vector<float> lv = parseNumbers(o->light, 3, "--light");
    const glm::vec3 L = glm::normalize(glm::vec3(lv[0], lv[1], lv[2]));
    const CasterGeometry& g = caster.geometry();
    ReceiverPlane plane;
    const glm::vec3 up = std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    (void)ReceiverPlane::make(g.bound_centre - 2.5f * g.bound_radius * L, L, up, 1.5f * g.bound_radius, o->res, plane);
    auto median = [&](auto&& f) {
      std::vector<double> t;
      for (int r = 0; r < o->repeats; ++r) {
        const auto a = std::chrono::steady_clock::now();
        f();
        t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
      }
      std::sort(t.begin(), t.end());
      return t[t.size() / 2];
    };
    for (const std::string& device : o->devices) {
      live::VulkanLive gpu;
      if (device == "vulkan") {
        try {
          gpu.init(caster);
        } catch (const Error& e) {
          if (e.kind() != Error::Kind::Device) throw;
          std::fprintf(stderr, "bench live: no Vulkan device (%s); skipped\n", e.what());
          continue;
        }
      } else if (device != "cpu") {
        throw Error("--device must be cpu or vulkan");
      }
      for (int m : o->rays) {
        live::LiveSettings s;
        s.rays = m;
        s.splat = o->splat == "vertex" ? live::Splat::Vertex : live::Splat::Flux;
        s.max_bounces = scene.bake.max_bounces;
        s.fresnel = scene.bake.fresnel;
        double frame, trace;
        if (device == "cpu") {
          frame = median([&] { (void)live::renderLiveCpu(caster, L, plane, s); });
          trace = median([&] { (void)live::traceRayGridCpu(caster, L, s); });
        } else {
          frame = median([&] { (void)gpu.render(L, plane, s); });
          trace = median([&] { (void)gpu.traceOnly(L, s); });
        }
        nlohmann::ordered_json j;
        j["device"] = device == "cpu" ? "cpu" : "vulkan:" + gpu.deviceName();
        j["rays"] = m;
        j["res"] = o->res;
        j["splat"] = o->splat;
        j["frames_per_s"] = 1.0 / frame;
        j["trace_only_per_s"] = 1.0 / trace;
        j["triangles"] = g.isMesh() ? g.mesh.triangles.size() : 0;
        std::printf("%s\n", j.dump().c_str());
        std::fflush(stdout);
      }
    }
    return 0;
  };
}

}  // namespace caustica::cli
