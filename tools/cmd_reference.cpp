// caustica reference SCENE.json --light ... --plane ... --up ... --extent ... --res N --photons P -o OUT
// The ground truth by brute force: the baker's physics onto the explicit receiver square.
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "caustica/baker/ball_lens.h"
#include "caustica/baker/caster.h"
#include "caustica/baker/error.h"
#include "caustica/baker/receiver_reference.h"
#include "commands.h"
#include "image_io.h"
#include "progress_bar.h"
#include "receiver_options.h"
#include "scene_options.h"

namespace caustica::cli {
namespace {

// The exact ball lens, the exact mean over each pixel (analytic/ball_lens.h, BallLensPupil).
Image closedFormImage(const Caster& caster, const SceneDesc& scene, const glm::vec3& L, const ReceiverPlane& plane) {
  const CasterGeometry& g = caster.geometry();
  const MaterialDesc& m = scene.caster.material;
  if (!g.analytic_sphere || scene.bake.fresnel || m.dispersive() || glm::length(m.absorption) > 0.0f ||
      m.type != format::MaterialType::Dielectric)
    throw Error("--closed-form needs the analytic dielectric sphere with fresnel off, one IOR and no absorption");
  if (!(glm::dot(plane.normal, L) > 1.0f - 1e-4f))
    throw Error("--closed-form needs the receiver plane to face the light (normal along --light)");
  const double R = g.sphere_radius, d = glm::dot(g.sphere_centre - plane.centre, L);
  if (!(d > R)) throw Error("--closed-form needs the receiver behind the sphere");
  const glm::vec3 axis_point = g.sphere_centre - float(d) * L;  // where the optical axis meets the plane
  const analytic::BallLensPupil pupil(d / R, 1.0, m.ior.x, 40000);
  Image im;
  im.width = im.height = plane.res;
  im.pixels.resize(std::size_t(plane.res) * plane.res);
  const double half = double(plane.extent) / plane.res / R;  // a pixel's half-width, in units of R
  for (int j = 0; j < plane.res; ++j)
    for (int i = 0; i < plane.res; ++i) {
      const glm::vec3 q = plane.pixelCentre(i, j) - axis_point;
      const double cx = glm::dot(q, plane.right) / R, cy = glm::dot(q, plane.up) / R;
      im.pixels[std::size_t(j) * plane.res + i] = glm::vec3(float(pupil.squareMean(cx, cy, half)));
    }
  return im;
}

}  // namespace

Run addReference(CLI::App& app) {
  struct Options {
    std::string scene;
    ReceiverOptions receiver;
    std::uint64_t photons = 10000000;
    std::uint64_t seed = 0;
    int threads = 0;
    bool quiet = false;
    bool closed_form = false;
    SceneOptions scene_options;
  };
  auto o = std::make_shared<Options>();
  app.add_option("scene", o->scene, "scene file (JSON)")->required();
  o->receiver.add(app, true, true, true);
  app.add_option("--photons", o->photons, "photons traced")->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 40));
  app.add_option("--seed", o->seed, "random seed (default: the scene's)");
  app.add_option("--threads", o->threads, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  app.add_flag("--quiet", o->quiet, "no progress output");
  o->scene_options.add(app);
  app.add_flag("--closed-form", o->closed_form,
               "the exact ball lens instead of photons (analytic sphere, fresnel off, no absorption, plane facing the light)");
  return [o]() {
    const SceneDesc scene = o->scene_options.load(o->scene);
    const ReceiverPlane plane_world = o->receiver.receiver();
    const glm::mat4 object_to_world = o->receiver.objectToWorld();
    const glm::mat4 world_to_object = glm::inverse(object_to_world);
    const Caster caster(scene.caster);
    if (!caster.geometry().analytic_sphere) warnAboutMesh(scene.caster.mesh_path, caster.geometry().report, scene.caster.material.type);
    if (o->closed_form) {
      const glm::vec3 light_object = glm::normalize(glm::mat3(world_to_object) * o->receiver.lightDirection());
      writeImage(o->receiver.output, closedFormImage(caster, scene, light_object, plane_world.transformed(world_to_object)),
                 {{"source", o->scene}, {"command", "reference --closed-form"}, {"light", o->receiver.light},
                  {"receiver", o->receiver.describePlane()}});
      return 0;
    }
    ProgressBar progress(o->quiet);
    const PathSettings path{scene.bake.fresnel, scene.bake.max_bounces};
    // A true point light (photons from it into the cone that subtends the caster: E / I), or the
    // directional light of the bake.
    const ReceiverPlane plane_object = plane_world.transformed(world_to_object);
    const std::uint64_t seed = o->seed ? o->seed : scene.bake.seed;
    const ReferenceImage ref =
        o->receiver.pointLight()
            ? traceReferencePoint(caster, path, glm::vec3(world_to_object * glm::vec4(o->receiver.lightPosition(), 1.0f)), plane_object,
                                  o->photons, seed, o->threads, &progress)
            : traceReference(caster, path, glm::normalize(glm::mat3(world_to_object) * o->receiver.lightDirection()), plane_object,
                             o->photons, seed, o->threads, &progress);
    progress.finish();
    Image image;
    image.width = image.height = plane_world.res;
    image.pixels = ref.pixels;
    // E / I of a point light is per world area (the photons' flux I Omega is the same in both
    // spaces, an object-space pixel is s^2 smaller); E / E0 of a directional light has no unit.
    if (o->receiver.pointLight()) {
      const float s = std::cbrt(std::fabs(glm::determinant(glm::mat3(object_to_world))));
      for (glm::vec3& p : image.pixels) p /= s * s;
    }
    writeImage(o->receiver.output, image,
               {{"source", o->scene}, {"command", "reference"}, {"light", o->receiver.describeLight()},
                {"pose", o->receiver.pose.empty() ? "identity" : o->receiver.pose},
                {"photons", std::to_string(o->photons)}, {"receiver", o->receiver.describePlane()}});
    if (!o->quiet)
      std::fprintf(stderr, "reference: %llu photons, %llu on the receiver\n", (unsigned long long)o->photons,
                   (unsigned long long)ref.photons_on_receiver);
    return 0;
  };
}

}  // namespace caustica::cli
