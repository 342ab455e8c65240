// caustica reference SCENE.json --light ... --plane ... --up ... --extent ... --res N --photons P -o OUT
// caustica reference SCENE.json --light ... --inscatter --camera ... --res N --photons P [--closed-form] -o OUT
// The ground truth by brute force: the baker's physics onto the explicit receiver square.
#include <cmath>
#include <cstdio>
#include <map>

#include <tbb/parallel_for.h>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "caustica/baker/ball_lens.h"
#include "caustica/baker/ball_lens_inscatter.h"
#include "caustica/baker/inscatter_reference.h"
#include "caustica/baker/caster.h"
#include "caustica/baker/error.h"
#include "caustica/baker/receiver_reference.h"
#include "commands.h"
#include "image_io.h"
#include "inscatter_options.h"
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

// --inscatter --closed-form: the exact ball lens in the medium (ball_lens_inscatter.h) along the
// image's central row, which must lie in a plane through the optical axis (an odd --res, and the
// camera's eye, target and horizontal direction coplanar with the axis); each of its pixels the
// mean over `columns` rays spread across the pixel's width. Every other row is 0 (compare --row).
Image closedFormInscatter(const Caster& caster, const SceneDesc& scene, const glm::vec3& L, const PinholeCamera& camera,
                          const Medium& medium, int columns) {
  const CasterGeometry& g = caster.geometry();
  const MaterialDesc& m = scene.caster.material;
  if (!g.analytic_sphere || scene.bake.fresnel || m.dispersive() || glm::length(m.absorption) > 0.0f ||
      m.type != format::MaterialType::Dielectric)
    throw Error("--closed-form needs the analytic dielectric sphere with fresnel off, one IOR and no absorption");
  if (medium.region.type != MediumRegion::Type::Everywhere) throw Error("--closed-form --inscatter needs the medium everywhere");
  if (camera.res % 2 == 0) throw Error("--closed-form --inscatter needs an odd --res (its central row is evaluated)");
  const glm::vec3 normal = camera.up;  // of the plane of the central row's rays
  if (std::fabs(glm::dot(normal, L)) > 1e-5f || std::fabs(glm::dot(normal, camera.eye - g.sphere_centre)) > 1e-5f * g.sphere_radius)
    throw Error("--closed-form --inscatter needs the camera's central row in a plane through the optical axis (eye, target and "
                "the sphere's centre on one plane that holds the light direction, the camera's right in it)");
  Image im;
  im.width = im.height = camera.res;
  im.pixels.assign(std::size_t(camera.res) * camera.res, glm::vec3(0.0f));
  const int row = camera.res / 2;
  tbb::parallel_for(0, camera.res, [&](int i) {
    glm::dvec3 sum(0.0);
    for (int k = 0; k < columns; ++k) {
      const glm::vec3 v = camera.direction(float(i) + (float(k) + 0.5f) / float(columns), float(row) + 0.5f);
      sum += analytic::ballLensInscatter(glm::dvec3(g.sphere_centre), glm::dvec3(L), glm::dvec3(camera.eye), glm::dvec3(v),
                                         INFINITY, g.sphere_radius, m.ior.x, medium);
    }
    im.pixels[std::size_t(row) * camera.res + std::size_t(i)] = glm::vec3(sum / double(columns));
  });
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
    InscatterChoice inscatter;
    float reach = 0.0f;
    std::string variance;
    double time = NAN;
  };
  auto o = std::make_shared<Options>();
  app.add_option("scene", o->scene, "scene file (JSON)")->required();
  o->receiver.add(app, true, false, true);
  o->inscatter.add(app);
  app.add_option("--reach", o->reach, "--inscatter: photons gathered to this distance from the caster's centre (default 6 r_b)")
      ->check(CLI::PositiveNumber);
  app.add_option("--variance", o->variance, "--inscatter: also write each pixel's variance to this image");
  addTimeOption(app, o->time);
  app.add_option("--photons", o->photons, "photons traced")->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 40));
  app.add_option("--seed", o->seed, "random seed (default: the scene's)");
  app.add_option("--threads", o->threads, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  app.add_flag("--quiet", o->quiet, "no progress output");
  o->scene_options.add(app);
  app.add_flag("--closed-form", o->closed_form,
               "the exact ball lens instead of photons (analytic sphere, fresnel off, no absorption, plane facing the light)");
  // --inscatter: the photons' single scattering gathered by the camera (inscatter_reference.h), or
  // with --closed-form the exact ball lens along the central row.
  auto inscatterReference = [](const Options& opt, const SceneDesc& scene) {
    opt.receiver.requireOutput();
    if (!opt.receiver.pose.empty() || opt.receiver.pointLight())
      throw Error("--inscatter takes the scene as it is: a directional --light, no --pose");
    const PinholeCamera camera = opt.inscatter.pinhole(opt.receiver.res);
    const Medium medium = opt.inscatter.resolve(&scene);
    const Caster caster(scene.caster);
    if (caster.geometry().isMesh()) warnAboutMesh(scene.caster.mesh_path, caster.geometry().report, scene.caster.material.type);
    const glm::vec3 L = opt.receiver.lightDirection();
    const std::map<std::string, std::string> attributes{
        {"source", opt.scene}, {"light", opt.receiver.light}, {"inscatter", opt.inscatter.describe()},
        {"command", opt.closed_form ? "reference --inscatter --closed-form" : "reference --inscatter"},
        {"photons", opt.closed_form ? "0" : std::to_string(opt.photons)}};
    if (opt.closed_form) {
      writeImage(opt.receiver.output, closedFormInscatter(caster, scene, L, camera, medium, 16), attributes);
      return 0;
    }
    ProgressBar progress(opt.quiet);
    InscatterSettings settings;
    settings.step = opt.inscatter.step, settings.reach = opt.reach;
    const InscatterImage ref = traceInscatterReference(caster, PathSettings{scene.bake.fresnel, scene.bake.max_bounces}, L, camera,
                                                       medium, opt.photons, opt.seed ? opt.seed : scene.bake.seed, settings,
                                                       opt.threads, &progress);
    progress.finish();
    Image image;
    image.width = image.height = camera.res;
    image.pixels = ref.pixels;
    writeImage(opt.receiver.output, image, attributes);
    if (!opt.variance.empty()) {
      image.pixels = ref.variance;
      writeImage(opt.variance, image, attributes);
    }
    if (!opt.quiet)
      std::fprintf(stderr, "reference --inscatter: %llu photons, %llu points in the image\n", (unsigned long long)opt.photons,
                   (unsigned long long)ref.points);
    return 0;
  };
  return [o, inscatterReference]() {
    SceneDesc scene = o->scene_options.load(o->scene);
    applyTime(scene, o->time);
    if (o->inscatter.on) return inscatterReference(*o, scene);
    o->receiver.requirePlane();
    const ReceiverPlane plane_world = o->receiver.receiver();
    const glm::mat4 object_to_world = o->receiver.objectToWorld();
    const glm::mat4 world_to_object = glm::inverse(object_to_world);
    const Caster caster(scene.caster);
    if (caster.geometry().isMesh()) warnAboutMesh(scene.caster.mesh_path, caster.geometry().report, scene.caster.material.type);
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
