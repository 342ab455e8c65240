// caustica view SCENE.json [ASSET] --light X,Y,Z [--camera EX,EY,EZ,TX,TY,TZ,FOV] [--pose ...]
//               [--method baked,beams,reference] [--medium JSON] -o view.png
// What a player would see: the caster (traced with the baker's optics), a checkered floor under
// direct light with the caster's shadow, the caustic on the floor and, in a medium (the scene's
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
#include "caustica/baker/optics.h"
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

struct ViewScene {
  const Caster& caster;
  const MaterialDesc& material;
  glm::mat4 world_from_object, object_from_world;
  glm::vec3 light;  // world, towards the light
  float floor_y, checker, eps;
  float exposure;            // picture value per unit of radiance / E0 (the floor's is albedo / pi E / E0)
  float far;                 // a distance beyond the scene: the medium's length along rays that leave it
  const Medium* medium;      // null: clear air
  // The floor's caustic as a light map (view_layers.h, as an engine would hold it), read with
  // bilinear filtering.
  ReceiverPlane floor_map;
  std::vector<glm::vec3> floor_texels;
};

// exp(-c_e l) over the part of the segment [a, b] inside the medium; 1 in clear air.
glm::vec3 transmittance(const ViewScene& s, const glm::vec3& a, const glm::vec3& b) {
  return s.medium == nullptr ? glm::vec3(1.0f) : attenuation(*s.medium, s.medium->region.lengthInside(a, b));
}

// The first specular surface of the caster along the world ray o + t d (d unit): a free-form
// patch's clip faces are crossed unchanged. Its world distance in `t` (+inf: none).
bool hitCaster(const ViewScene& s, const glm::vec3& o, const glm::vec3& d, SurfaceHit& hit, float& t) {
  glm::vec3 oo(s.object_from_world * glm::vec4(o, 1.0f));
  const glm::vec3 dd = glm::mat3(s.object_from_world) * d;
  const float scale = glm::length(dd);
  float travelled = 0.0f;
  for (int face = 0; face < 8; ++face) {
    if (!s.caster.intersect(oo, dd / scale, hit)) break;
    if (!hit.passthrough) {
      t = (travelled + hit.t) / scale;
      return true;
    }
    travelled += hit.t + s.eps, oo += (hit.t + s.eps) * (dd / scale);
  }
  t = INFINITY;
  return false;
}

// The light map at floor point q: bilinear between texel centres, zero outside.
glm::vec3 floorMapValue(const ViewScene& s, const glm::vec3& q) {
  const ReceiverPlane& m = s.floor_map;
  const glm::vec3 d = q - m.centre;
  const float x = (glm::dot(d, m.right) / m.extent + 1.0f) * 0.5f * float(m.res) - 0.5f;
  const float y = (1.0f - glm::dot(d, m.up) / m.extent) * 0.5f * float(m.res) - 0.5f;
  if (!(x > -1.0f && y > -1.0f && x < float(m.res) && y < float(m.res))) return glm::vec3(0.0f);
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  const float fx = x - float(x0), fy = y - float(y0);
  auto texel = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= m.res || j >= m.res) return glm::vec3(0.0f);
    return s.floor_texels[std::size_t(j) * std::size_t(m.res) + std::size_t(i)];
  };
  return glm::mix(glm::mix(texel(x0, y0), texel(x0 + 1, y0), fx), glm::mix(texel(x0, y0 + 1), texel(x0 + 1, y0 + 1), fx), fy);
}

glm::vec3 sky(const glm::vec3& d) {
  const float t = 0.5f * (d.y + 1.0f);
  return glm::mix(glm::vec3(0.9f, 0.9f, 0.85f), glm::vec3(0.35f, 0.55f, 0.9f), t);
}

// Floor radiance: albedo / pi times (direct light, shadowed by the caster, plus the caustic).
glm::vec3 shadeFloor(const ViewScene& s, const glm::vec3& q) {
  const glm::vec3 up(0, 1, 0);
  const int cx = int(std::floor(q.x / s.checker)), cz = int(std::floor(q.z / s.checker));
  const glm::vec3 albedo = ((cx + cz) & 1) ? glm::vec3(0.75f) : glm::vec3(0.35f);
  SurfaceHit hit;
  float t_hit;
  const bool shadowed = hitCaster(s, q + s.eps * s.light, s.light, hit, t_hit);
  const float direct = shadowed ? 0.0f : std::max(0.0f, glm::dot(up, s.light));
  // The light's path through the medium to q, taken straight towards the light (the view's
  // approximation; the caustic layers themselves are not attenuated on the way to the floor).
  const glm::vec3 light_path = transmittance(s, q, q + s.far * s.light);
  return albedo / kPiF * (glm::vec3(direct) + floorMapValue(s, q)) * light_path * s.exposure + 0.08f * albedo;
}

glm::vec3 trace(const ViewScene& s, glm::vec3 o, glm::vec3 d, bool inside = false) {
  glm::vec3 throughput(1.0f);
  for (int bounce = 0; bounce < 12; ++bounce) {
    // The caster is met in its object space (through hitCaster); the floor is tested in world space.
    SurfaceHit hit;
    float t_caster;
    const bool hit_caster = hitCaster(s, o, d, hit, t_caster);
    const float t_floor = d.y < 0.0f ? (s.floor_y - o.y) / d.y : INFINITY;
    // Inside a closed caster the floor cannot be seen; an open one's interior (water) holds it.
    if ((!inside || s.caster.openInterior()) && t_floor > 0.0f && t_floor < t_caster) {
      const glm::vec3 q = o + t_floor * d;
      return throughput * transmittance(s, o, q) * shadeFloor(s, q);
    }
    if (!hit_caster) return throughput * transmittance(s, o, o + s.far * d) * sky(d);
    throughput *= transmittance(s, o, o + t_caster * d);
    // Specular event: the most likely branch, with the other's weight kept (a preview, not physics).
    const glm::vec3 d_obj = glm::normalize(glm::mat3(s.object_from_world) * d);
    const glm::vec3 p_obj(s.object_from_world * glm::vec4(o + t_caster * d, 1.0f));
    const glm::vec3 ng = hit.geometric_normal;
    const bool entering = glm::dot(d_obj, ng) < 0.0f;
    const glm::vec3 n = entering ? hit.shading_normal : -hit.shading_normal;
    glm::vec3 next;
    if (s.material.type == format::MaterialType::Metal) {
      next = reflect(d_obj, n);
      throughput *= s.material.reflectance;
    } else {
      if (inside) throughput *= glm::exp(-s.material.absorption * hit.t);
      const float eta = entering ? 1.0f / s.material.ior.y : s.material.ior.y;
      const float F = fresnelDielectric(-glm::dot(d_obj, n), eta);
      glm::vec3 refracted;
      if (F < 1.0f && refract(d_obj, n, eta, refracted)) {
        // Add the reflected sky once, follow the refracted ray.
        if (entering) return throughput * (F * sky(glm::normalize(glm::mat3(s.world_from_object) * reflect(d_obj, n))) +
                                           (1.0f - F) * trace(s, glm::vec3(s.world_from_object * glm::vec4(p_obj - s.eps * ng, 1.0f)),
                                                              glm::normalize(glm::mat3(s.world_from_object) * refracted), true));
        next = refracted;
        throughput *= 1.0f - F;
        inside = false;
      } else {
        next = reflect(d_obj, n);
      }
      if (!entering && glm::dot(next, ng) < 0.0f) inside = true;
    }
    const glm::vec3 side = glm::dot(next, ng) > 0.0f ? ng : -ng;
    o = glm::vec3(s.world_from_object * glm::vec4(p_obj + s.eps * side, 1.0f));
    d = glm::normalize(glm::mat3(s.world_from_object) * next);
  }
  return throughput * sky(d);
}

// The distance along the world ray o + t d (d unit) to the first surface it meets: the caster or the floor.
float firstSurface(const ViewScene& s, const glm::vec3& o, const glm::vec3& d) {
  SurfaceHit hit;
  float t_caster;
  (void)hitCaster(s, o, d, hit, t_caster);
  const float t_floor = d.y < 0.0f ? (s.floor_y - o.y) / d.y : INFINITY;
  return std::min(t_caster, t_floor > 0.0f ? t_floor : INFINITY);
}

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
    ViewScene s{caster, scene.caster.material, pose, glm::inverse(pose), light, lowest, 0.5f * r, 1e-4f * r, o->exposure, 1e3f * r,
                has_medium ? &medium : nullptr, ReceiverPlane{}, {}};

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
    const float asset_reach = baked ? asset.view().header().volume_radius * pose_scale : 0.0f;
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
          depth[std::size_t(j) * std::size_t(width) + std::size_t(i)] = firstSurface(s, eye, camera.direction(float(i) + 0.5f, float(j) + 0.5f));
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
              c += trace(s, eye, glm::normalize(camera.forward + u * camera.right + v * camera.up));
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
