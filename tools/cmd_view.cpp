// caustica view SCENE.json [ASSET] --light X,Y,Z [--camera EX,EY,EZ,TX,TY,TZ,FOV] [--pose ...]
//               [--method baked,beams,reference] [--medium JSON] -o view.png
// What a player would see (baker/include/caustica/baker/scene_preview.h): the caster traced with
// the one surface event, a checkered floor under direct light with the caster's shadow, the
// caustic on the floor and, in a medium (the scene's
// "medium" or --medium), the caustic's light scattered towards the eye along each pixel's ray up
// to the first surface: the light shafts. Each caustic layer by the method asked for
// (view_layers.h); several methods side by side, with compare's metrics of each layer against
// the reference. The world is y-up; the floor is the plane under the caster's lowest point (a
// free-form patch's: its box), or --floor.
#include <algorithm>
#include <chrono>
#include <map>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "caustica/baker/caster.h"
#include "caustica/constants.h"
#include "caustica/baker/error.h"
#include "caustica/baker/scene_preview.h"
#include "caustica/runtime.h"
#include "commands.h"
#include "image_io.h"
#include "image_metrics.h"
#include "inscatter_options.h"
#include "live_options.h"
#include "lookup_options.h"
#include "receiver_options.h"
#include "scene_options.h"
#include "view_layers.h"

namespace caustica::cli {
namespace {

std::vector<ViewMethod> parseMethods(const std::string& text) {
  std::vector<ViewMethod> out;
  std::stringstream in(text);
  for (std::string m; std::getline(in, m, ',');) {
    ViewMethod v;
    if (m == "baked") v = ViewMethod::Baked;
    else if (m == "beams") v = ViewMethod::Beams;
    else if (m == "reference") v = ViewMethod::Reference;
    else throw Error("--method: '" + m + "' is none of baked, beams, reference");
    if (std::find(out.begin(), out.end(), v) != out.end()) throw Error("--method names '" + m + "' twice");
    out.push_back(v);
  }
  if (out.empty()) throw Error("--method names no method");
  return out;
}


}  // namespace

Run addView(CLI::App& app) {
  struct Options {
    std::string scene, asset, light = "0.4,1,0.3", camera, pose, output, methods = "baked", layers;
    int width = 640, floor_res = 512, block = 1;
    float floor = NAN, reach = 0.0f, exposure = 2.5f;
    double time = NAN;
    std::uint64_t photons = 2000000;
    LookupChoice lookup;
    LiveChoice live;
    InscatterChoice inscatter;
    SceneOptions scene_options;
  };
  auto o = std::make_shared<Options>();
  app.add_option("scene", o->scene, "scene file (JSON) of the caster")->required();
  app.add_option("asset", o->asset, "its baked asset (.caustic): needed by --method baked");
  app.add_option("--light", o->light, "direction towards the light, world space (y up): X,Y,Z");
  app.add_option("--camera", o->inscatter.camera, "EX,EY,EZ,TX,TY,TZ,FOV: eye, target, vertical field of view in degrees");
  app.add_option("--width", o->width, "picture width (height 3/4 of it; in a medium the picture is square)")->check(CLI::Range(16, 8192));
  app.add_option("-o,--output", o->output, "picture (.png or .exr); several methods side by side")->required();
  app.add_option("--method", o->methods,
                 "the caustic layers by baked (the asset), beams (the live mode) or reference (photons); a comma list renders each "
                 "side by side and prints each layer's error against the reference (JSON lines)");
  app.add_option("--medium", o->inscatter.medium, "the medium as JSON, overriding the scene's (see reference --inscatter)");
  app.add_option("--floor", o->floor, "the floor's height (world y; default: under the caster's lowest point)");
  app.add_option("--exposure", o->exposure, "picture value per unit of radiance / E0 (the caustic's and the direct light's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--floor-res", o->floor_res, "texels a side of the floor's light map")->check(CLI::Range(8, 4096));
  app.add_option("--photons", o->photons, "--method reference: photons for each layer")->check(CLI::Range(std::uint64_t(1000), std::uint64_t(1) << 40));
  app.add_option("--reach", o->reach, "beams and reference: light gathered to this distance from the caster's centre "
                                      "(default: the asset's volume radius, else 6 r_b)")
      ->check(CLI::PositiveNumber);
  app.add_option("--step", o->inscatter.step, "baked: the march's step in volume cells (default 0.5)")->check(CLI::PositiveNumber);
  app.add_option("--layers", o->layers, "also write each method's layers to this folder: METHOD_floor.exr (E / E0 on "
                                        "the floor's light map) and METHOD_inscatter.exr (L / E0, in a medium)");
  app.add_option("--block", o->block, "the metrics on N x N block means of each layer (as compare --block)")->check(CLI::Range(1, 64));
  app.add_option("--beam-integral", o->inscatter.integral, "beams: integrated (paper 002 eq. 4) or one-sample (eq. 5)")
      ->check(CLI::IsMember({"integrated", "one-sample"}));
  addPoseOption(app, o->pose);
  addTimeOption(app, o->time);
  o->lookup.add(app, "--lookup");
  o->lookup.addWaveBlend(app);
  o->live.add(app);
  o->scene_options.add(app);
  return [o]() {
    SceneDesc scene = o->scene_options.load(o->scene);
    applyTime(scene, o->time);
    const std::vector<ViewMethod> methods = parseMethods(o->methods);
    const bool baked = std::find(methods.begin(), methods.end(), ViewMethod::Baked) != methods.end();
    const bool only_baked = baked && methods.size() == 1;
    if (baked && o->asset.empty()) throw Error("--method baked needs the ASSET");
    if (o->live.non_beams_option->count() > 0 && std::find(methods.begin(), methods.end(), ViewMethod::Beams) == methods.end())
      throw Error("--non-beams is for --method beams (the live mode's splat and beams)");
    if (o->floor_res % o->block != 0 || o->width % o->block != 0)
      throw Error("--block " + std::to_string(o->block) + " does not divide --floor-res and --width");
    if (!only_baked && !o->pose.empty()) throw Error("--method beams and reference take the scene as it is: no --pose");
    const bool has_medium = scene.has_medium || !o->inscatter.medium.empty();
    const Medium medium = has_medium ? o->inscatter.resolve(&scene) : Medium{};
    if (has_medium && !o->pose.empty()) throw Error("view with a medium takes the scene as it is: no --pose");
    const Caster caster(scene.caster);
    if (caster.geometry().isMesh()) warnAboutMesh(scene.caster.mesh_path, caster.geometry().report, scene.caster.material.type);
    CausticAsset asset;
    if (baked)
      if (Status st = asset.openFile(o->asset, toolOpenOptions()); !st.ok()) throw Error(st.message);
    const std::vector<float> lv = parseNumbers(o->light, 3, "--light");
    const glm::vec3 light = glm::normalize(glm::vec3(lv[0], lv[1], lv[2]));
    const glm::mat4 pose = parsePose(o->pose);
    const CasterGeometry& g = caster.geometry();
    const glm::vec3 O(pose * glm::vec4(g.bound_centre, 1.0f));
    const float pose_scale = std::cbrt(std::fabs(glm::determinant(glm::mat3(pose))));
    const float r = g.bound_radius * pose_scale;
    float lowest = O.y - r;
    if (g.isMesh()) {
      lowest = INFINITY;
      for (const glm::vec3& p : g.mesh.positions) lowest = std::min(lowest, glm::vec3(pose * glm::vec4(p, 1.0f)).y);
    } else if (g.free_form) {
      lowest = g.free_form_desc.bounds_min.y - 1e-3f * r;  // a pool's floor: just under its box
    }
    if (!std::isnan(o->floor)) lowest = o->floor;
    ScenePreview s(caster);
    s.world_from_object = pose, s.object_from_world = glm::inverse(pose);
    s.light = light, s.floor_y = lowest, s.checker = 0.5f * r, s.exposure = o->exposure, s.far = 1e3f * r;
    s.medium = has_medium ? &medium : nullptr;

    // 1. Where the caustic layers come from.
    ViewSources src(scene, caster, light);
    if (baked) {
      src.asset = &asset;
      src.frame = asset.prepare(light, pose, o->lookup.options());
      src.object_to_world = pose;
      checkFrame(src.frame);
    }
    src.live = o->live.settings(scene);
    src.integral = o->inscatter.beamIntegral();
    src.photons = o->photons;
    src.seed = scene.bake.seed;
    const float asset_reach = baked ? asset.header().volume_radius * pose_scale : 0.0f;
    src.reach = o->reach > 0.0f ? o->reach : baked ? asset_reach : 6.0f * r;
    if (o->inscatter.step > 0.0f) src.march.step = o->inscatter.step;
    // The floor's light map: the square of the reach about the point under O.
    if (!ReceiverPlane::make(glm::vec3(O.x, lowest, O.z), glm::vec3(0, 1, 0), glm::vec3(0, 0, -1), baked ? asset_reach : src.reach,
                             o->floor_res, s.floor_map))
      throw Error("cannot place the floor's light map");

    // 2. The camera: a pinhole (square) in a medium, where the in-scattering layers need one.
    glm::vec3 eye = O + r * glm::vec3(2.6f, 2.0f, 3.4f), target = O - glm::vec3(0, 0.35f * r, 0);
    float fov = 40.0f;
    if (!o->inscatter.camera.empty()) {
      const std::vector<float> c = parseNumbers(o->inscatter.camera, 7, "--camera");
      eye = glm::vec3(c[0], c[1], c[2]), target = glm::vec3(c[3], c[4], c[5]), fov = c[6];
    }
    const int width = o->width, height = has_medium ? o->width : o->width * 3 / 4;
    PinholeCamera camera;
    if (!PinholeCamera::make(eye, target, fov, width, camera))
      throw Error("--camera: the target must differ from the eye and the field of view be in (0, 179) degrees");
    std::vector<float> depth;
    if (has_medium) {
      depth.resize(std::size_t(width) * std::size_t(width));
      for (int j = 0; j < width; ++j)
        for (int i = 0; i < width; ++i)
          depth[std::size_t(j) * std::size_t(width) + std::size_t(i)] = s.firstSurface(eye, camera.direction(float(i) + 0.5f, float(j) + 0.5f));
    }
    const float tan_half = std::tan(glm::radians(fov) * 0.5f), aspect = float(width) / float(height);

    // 3. Per method: its layers, then the picture (2 x 2 rays a pixel for the surfaces; the
    //    in-scattering of the pixel's centre ray added).
    struct Layers {
      std::vector<glm::vec3> floor, inscatter;
      double seconds = 0.0;
    };
    std::vector<Layers> layers;
    Image picture;
    picture.width = width * int(methods.size());
    picture.height = height;
    picture.pixels.assign(std::size_t(picture.width) * std::size_t(height), glm::vec3(0.0f));
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const auto start = std::chrono::steady_clock::now();
      Layers L;
      L.floor = floorLayer(methods[m], src, s.floor_map);
      if (has_medium) L.inscatter = inscatterLayer(methods[m], src, camera, medium, depth);
      L.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      s.floor_texels = L.floor;
      if (!o->layers.empty()) {
        const std::string stem = o->layers + "/" + methodName(methods[m]);
        const std::map<std::string, std::string> about{{"source", o->scene}, {"command", "view"}, {"method", methodName(methods[m])},
                                                       {"light", o->light}};
        writeImage(stem + "_floor.exr", Image{o->floor_res, o->floor_res, L.floor}, about);
        if (has_medium) writeImage(stem + "_inscatter.exr", Image{width, width, L.inscatter}, about);
      }
      tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
        for (int j = rows.begin(); j != rows.end(); ++j)
          for (int i = 0; i < width; ++i) {
            glm::vec3 c(0.0f);
            for (int k = 0; k < 4; ++k) {  // 2 x 2 supersampling
              const float u = (2.0f * (float(i) + 0.25f + 0.5f * float(k & 1)) / float(width) - 1.0f) * tan_half * aspect;
              const float v = (1.0f - 2.0f * (float(j) + 0.25f + 0.5f * float(k >> 1)) / float(height)) * tan_half;
              c += s.radiance(eye, glm::normalize(camera.forward + u * camera.right + v * camera.up));
            }
            c *= 0.25f;
            if (has_medium) c += s.exposure * L.inscatter[std::size_t(j) * std::size_t(width) + std::size_t(i)];
            picture.pixels[std::size_t(j) * std::size_t(picture.width) + m * std::size_t(width) + std::size_t(i)] = c;
          }
      });
      layers.push_back(std::move(L));
    }
    writePicture(o->output, picture);

    // 4. Each layer's error against the reference's, when it was rendered too.
    const auto ref = std::find(methods.begin(), methods.end(), ViewMethod::Reference);
    if (methods.size() > 1 && ref != methods.end()) {
      const Layers& R = layers[std::size_t(ref - methods.begin())];
      for (std::size_t m = 0; m < methods.size(); ++m) {
        nlohmann::ordered_json j;
        j["method"] = methodName(methods[m]);
        j["seconds"] = layers[m].seconds;
        if (methods[m] != ViewMethod::Reference) {
          const auto blocks = [&](const std::vector<glm::vec3>& layer, int side) { return blockMeans(Image{side, side, layer}, o->block).pixels; };
          j["floor"] = toJson(measureImage(blocks(layers[m].floor, o->floor_res), blocks(R.floor, o->floor_res)));
          if (has_medium)
            j["inscatter"] = toJson(measureImage(blocks(layers[m].inscatter, width), blocks(R.inscatter, width)));
        }
        std::printf("%s\n", j.dump().c_str());
      }
    }
    return 0;
  };
}

}  // namespace caustica::cli
