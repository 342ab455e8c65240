// caustica view SCENE.json ASSET --light X,Y,Z [--camera EX,EY,EZ,TX,TY,TZ,FOV] [--pose ...] -o view.png
// What a player would see: the caster (traced with the baker's optics), a checkered floor under
// direct light with the caster's shadow, and the caustic from the runtime lookup added on the
// floor. The world is y-up; the floor is the plane under the caster's lowest point.
#include <algorithm>
#include <cmath>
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
#include "lookup_options.h"
#include "receiver_options.h"
#include "scene_options.h"

namespace caustica::cli {
namespace {

struct ViewScene {
  const Caster& caster;
  const MaterialDesc& material;
  const CausticAsset& asset;
  CausticFrame frame;
  glm::mat4 world_from_object, object_from_world;
  glm::vec3 light;  // world, towards the light
  float floor_y, checker, eps;
  // Wavefront assets: the floor's caustic as a light map (each texel the exact mean of the
  // lookup over it, as an engine would splat it once a frame), read with bilinear filtering.
  ReceiverPlane floor_map;
  std::vector<glm::vec3> floor_texels;
};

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
  const glm::vec3 q_obj(s.object_from_world * glm::vec4(q, 1.0f));
  const glm::vec3 l_obj = glm::normalize(glm::mat3(s.object_from_world) * s.light);
  SurfaceHit hit;
  const bool shadowed = s.caster.intersect(q_obj + s.eps * l_obj, l_obj, hit);
  const float direct = shadowed ? 0.0f : std::max(0.0f, glm::dot(up, s.light));
  const glm::vec3 caustic = s.floor_texels.empty() ? s.asset.lookup(s.frame, q, up) : floorMapValue(s, q);
  return albedo / kPiF * (glm::vec3(direct) + caustic) * 2.5f + 0.08f * albedo;
}

glm::vec3 trace(const ViewScene& s, glm::vec3 o, glm::vec3 d, bool inside = false) {
  glm::vec3 throughput(1.0f);
  for (int bounce = 0; bounce < 12; ++bounce) {
    // Object-space ray for the caster; the floor is tested in world space.
    const glm::vec3 oo(s.object_from_world * glm::vec4(o, 1.0f));
    const glm::vec3 dd = glm::mat3(s.object_from_world) * d;
    const float scale = glm::length(dd);
    SurfaceHit hit;
    const bool hit_caster = s.caster.intersect(oo, dd / scale, hit);
    const float t_caster = hit_caster ? hit.t / scale : INFINITY;
    const float t_floor = d.y < 0.0f ? (s.floor_y - o.y) / d.y : INFINITY;
    if (!inside && t_floor > 0.0f && t_floor < t_caster) return throughput * shadeFloor(s, o + t_floor * d);
    if (!hit_caster) return throughput * sky(d);
    // Specular event: the most likely branch, with the other's weight kept (a preview, not physics).
    const glm::vec3 p_obj = oo + hit.t * (dd / scale);
    const glm::vec3 ng = hit.geometric_normal;
    const glm::vec3 d_obj = dd / scale;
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

}  // namespace

Run addView(CLI::App& app) {
  struct Options {
    std::string scene, asset, light = "0.4,1,0.3", camera, pose, output;
    int width = 640;
    LookupChoice lookup;
    SceneOptions scene_options;
  };
  auto o = std::make_shared<Options>();
  app.add_option("scene", o->scene, "scene file (JSON) of the caster")->required();
  app.add_option("asset", o->asset, "its baked asset (.caustic)")->required();
  app.add_option("--light", o->light, "direction towards the light, world space (y up): X,Y,Z");
  app.add_option("--camera", o->camera, "EX,EY,EZ,TX,TY,TZ,FOV: eye, target, vertical field of view in degrees");
  app.add_option("--width", o->width, "picture width (height is 3/4 of it)")->check(CLI::Range(16, 8192));
  app.add_option("-o,--output", o->output, "picture (.png or .exr)")->required();
  addPoseOption(app, o->pose);
  o->lookup.add(app);
  o->lookup.addWaveBlend(app);
  o->scene_options.add(app);
  return [o]() {
    const SceneDesc scene = o->scene_options.load(o->scene);
    const Caster caster(scene.caster);
    if (caster.geometry().isMesh()) warnAboutMesh(scene.caster.mesh_path, caster.geometry().report, scene.caster.material.type);
    CausticAsset asset;
    if (Status st = asset.openFile(o->asset, toolOpenOptions()); !st.ok()) throw Error(st.message);
    const std::vector<float> lv = parseNumbers(o->light, 3, "--light");
    const glm::vec3 light = glm::normalize(glm::vec3(lv[0], lv[1], lv[2]));
    const glm::mat4 pose = parsePose(o->pose);
    const CasterGeometry& g = caster.geometry();
    const glm::vec3 O(pose * glm::vec4(g.bound_centre, 1.0f));
    const float r = g.bound_radius * std::cbrt(std::fabs(glm::determinant(glm::mat3(pose))));
    float lowest = O.y - r;
    if (g.isMesh()) {
      lowest = INFINITY;
      for (const glm::vec3& p : g.mesh.positions) lowest = std::min(lowest, glm::vec3(pose * glm::vec4(p, 1.0f)).y);
    }
    ViewScene s{caster, scene.caster.material, asset, asset.prepare(light, pose, o->lookup.options()),
                pose, glm::inverse(pose), light, lowest, 0.5f * r, 1e-4f * r, ReceiverPlane{}, {}};
    checkFrame(s.frame);
    if (asset.view().header().volume_type == format::VolumeType::Wavefront) {
      // The floor square within the asset's reach around the point under O, 1024^2 texels.
      const float reach = asset.view().header().volume_radius * std::cbrt(std::fabs(glm::determinant(glm::mat3(pose))));
      if (!ReceiverPlane::make(glm::vec3(O.x, lowest, O.z), glm::vec3(0, 1, 0), glm::vec3(0, 0, -1), reach, 1024, s.floor_map))
        throw Error("cannot place the floor's light map");
      s.floor_texels = exactWavefrontMeans(asset, s.frame, s.floor_map, pose);
    }
    glm::vec3 eye = O + r * glm::vec3(2.6f, 2.0f, 3.4f), target = O - glm::vec3(0, 0.35f * r, 0);
    float fov = 40.0f;
    if (!o->camera.empty()) {
      const std::vector<float> c = parseNumbers(o->camera, 7, "--camera");
      eye = glm::vec3(c[0], c[1], c[2]), target = glm::vec3(c[3], c[4], c[5]), fov = c[6];
    }
    const glm::vec3 fwd = glm::normalize(target - eye);
    const glm::vec3 right = glm::normalize(glm::cross(fwd, glm::vec3(0, 1, 0)));
    const glm::vec3 up = glm::cross(right, fwd);
    Image image;
    image.width = o->width;
    image.height = o->width * 3 / 4;
    image.pixels.resize(std::size_t(image.width) * image.height);
    const float tan_half = std::tan(glm::radians(fov) * 0.5f);
    tbb::parallel_for(tbb::blocked_range<int>(0, image.height), [&](const tbb::blocked_range<int>& rows) {
      for (int j = rows.begin(); j != rows.end(); ++j)
        for (int i = 0; i < image.width; ++i) {
          glm::vec3 c(0.0f);
          for (int k = 0; k < 4; ++k) {  // 2 x 2 supersampling
            const float u = (2.0f * (i + 0.25f + 0.5f * (k & 1)) / image.width - 1.0f) * tan_half * image.width / image.height;
            const float v = (1.0f - 2.0f * (j + 0.25f + 0.5f * (k >> 1)) / image.height) * tan_half;
            c += trace(s, eye, glm::normalize(fwd + u * right + v * up));
          }
          image.pixels[std::size_t(j) * image.width + i] = 0.25f * c;
        }
    });
    writePicture(o->output, image);
    return 0;
  };
}

}  // namespace caustica::cli
