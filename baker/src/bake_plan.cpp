// The bake's plan (bake_plan.h): everything resolved before a sample is traced.
#include "caustica/baker/bake_plan.h"

#include <tbb/info.h>

#include <cmath>

#include "caustica/baker/error.h"
#include "caustica/baker/fnv1a.h"
#include "caustica/baker/symmetry.h"
#include "caustica/basis.h"
#include "caustica/constants.h"
#include "caustica/format/byte_io.h"
#include "caustica/geodesic_sphere.h"
#include "caustica/light_domain.h"

namespace caustica {

std::uint64_t sceneHash(const CasterGeometry& caster, const SceneDesc& scene, const format::AssetHeader& resolved,
                        const format::SymmetryAxis& axis, const std::vector<float>& shell_radii, float roulette) {
  Fnv1a h;
  // 1. The resolved header, as the asset stores it: the frame (O, r_b) the symmetry chose, the
  //    symmetry, material, volume, photons, seed, bounces, Fresnel, channels. All but its own hash
  //    and the geodesic level (vertex i of level k is vertex i of every finer level: --reuse takes
  //    a coarser bake's samples).
  format::AssetHeader canonical = resolved;
  canonical.scene_hash = 0;
  canonical.geodesic_level = 0;
  std::vector<std::uint8_t> bytes;
  format::encodeHeader(canonical, bytes);
  h.bytes(bytes.data(), bytes.size());
  // 2. What places the samples and shells in that frame.
  for (float f : axis.axis) h.value(f);
  for (float f : axis.reference) h.value(f);
  h.value(std::uint64_t(shell_radii.size()));
  h.bytes(shell_radii.data(), shell_radii.size() * sizeof(float));
  // 3. The caster's geometry and the scene's settings that the header does not hold.
  h.value(caster.analytic_sphere);
  if (caster.analytic_sphere) {
    h.value(caster.sphere_centre);
    h.value(caster.sphere_radius);
  } else if (caster.free_form) {
    const FreeFormDesc& f = caster.free_form_desc;
    h.value(f.A), h.value(f.b), h.value(f.c), h.value(f.bounds_min), h.value(f.bounds_max), h.value(f.time), h.value(f.open_interior);
    h.value(f.bound_centre), h.value(f.bound_radius);
    for (const Perturbation& p : f.perturbations)
      h.value(p.centre), h.value(p.radius), h.value(p.amplitude), h.value(p.velocity), h.value(p.frequency), h.value(p.phase);
  } else {
    h.bytes(caster.mesh.positions.data(), caster.mesh.positions.size() * sizeof(glm::vec3));
    h.bytes(caster.mesh.normals.data(), caster.mesh.normals.size() * sizeof(glm::vec3));
    h.bytes(caster.mesh.triangles.data(), caster.mesh.triangles.size() * sizeof(glm::uvec3));
  }
  // The material, the volume's type, radius, resolution, shells, encoding and levels, the photons,
  // seed, bounces and Fresnel are the header's (above); what shapes a payload and is not there:
  const VolumeDesc& v = scene.bake.volume;
  h.value(v.voxel), h.value(v.prune), h.value(v.coarsen);  // the vdb cook
  h.value(v.derivatives), h.value(v.derivative_step_deg);   // the wavefront's derivative moves
  if (v.encoding == format::Encoding::CompactWave)          // and a compact payload's precision
    h.value(v.compact.position_shift), h.value(v.compact.direction_shift), h.value(v.compact.transmittance_step),
        h.value(v.compact.dx_step), h.value(v.compact.dw_step), h.value(v.compact.ghost_position_shift),
        h.value(v.compact.ghost_direction_shift), h.value(v.compact.derivative_relative_step);
  h.value(roulette);
  if (v.fluence) {  // (the channel itself is the header's `channels`; the medium that attenuates it)
    h.value(scene.has_medium);
    if (scene.has_medium) {
      const Medium& m = scene.medium;
      h.value(m.scattering), h.value(m.absorption), h.value(m.region.type), h.value(m.region.min), h.value(m.region.max);
      h.value(m.region.point), h.value(m.region.normal);
    }
  }
  return h.digest();
}

BakePlan planBake(const SceneDesc& scene, const BakeOptions& options, const Caster& caster) {
  BakePlan plan;
  plan.scene = scene;
  plan.threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  plan.photons = options.photons > 0 ? options.photons : scene.bake.photons;
  const CasterGeometry& g = caster.geometry();
  plan.path.fresnel = scene.bake.fresnel;
  plan.path.max_bounces = scene.bake.max_bounces;
  if (!options.roulette) plan.path.roulette_threshold = 0.0f;

  // 1. Symmetry: detected ("auto") or taken from the scene (symmetry.h states the rules).
  DetectedSymmetry sym;
  if (scene.bake.symmetry == "sphere") {
    // Asserted, not detected; but the centre is still the caster's own (the analytic sphere's,
    // or a mesh's vertex centroid): the lookup rotates about it.
    sym = detectSymmetry(g);
    sym.type = format::Symmetry::Sphere;
  } else if (scene.bake.symmetry == "auto" || scene.bake.symmetry == "axial") {
    sym = detectSymmetry(g);
    if (scene.bake.symmetry == "axial" && sym.type == format::Symmetry::Sphere) sym.type = format::Symmetry::Axial;
    if (scene.bake.symmetry == "axial" && sym.type != format::Symmetry::Axial)
      throw Error("bake.symmetry is 'axial' but the caster has no symmetry axis (rings of >= 16 vertices within 1e-4 r_b)");
  }

  // 2. The frame (O, r_b): the bounding sphere, centred on the symmetry centre of a symmetric
  //    mesh so that the lookup's rotations about it are exact.
  glm::vec3 O = g.bound_centre;
  float r_b = g.bound_radius;
  if (sym.type != format::Symmetry::None && g.isMesh()) {
    O = sym.centre;
    float r2 = 0.0f;
    for (const glm::vec3& p : g.mesh.positions) r2 = std::max(r2, glm::dot(p - O, p - O));
    r_b = std::sqrt(r2);
  }

  // 3. Header: the caster's frame and material.
  format::AssetHeader& h = plan.header;
  h.centre = {O.x, O.y, O.z};
  h.bounding_radius = r_b;
  h.material = scene.caster.material.type;
  for (int c = 0; c < 3; ++c) {
    h.ior[c] = scene.caster.material.ior[c];
    h.absorption[c] = scene.caster.material.absorption[c];
    h.reflectance[c] = scene.caster.material.reflectance[c];
  }
  h.geodesic_level = scene.bake.light_level;
  h.photons_per_sample = plan.photons;
  h.seed = scene.bake.seed;
  h.max_bounces = scene.bake.max_bounces;
  h.fresnel = scene.bake.fresnel ? 1u : 0u;
  h.symmetry = sym.type;

  // 4. Light samples.
  if (sym.type == format::Symmetry::Sphere) {
    // One sample serves every light direction: the lookup rotates onto it exactly.
    plan.lights.push_back(format::LightSample{0, {0.0f, 0.0f, 1.0f}});
  } else if (sym.type == format::Symmetry::Axial) {
    // Polar angles in the half-plane of (axis, reference); the lookup rotates about the axis.
    const glm::vec3 a = glm::normalize(sym.axis);
    const glm::vec3 e = perpendicular(a);
    plan.axis = format::SymmetryAxis{{a.x, a.y, a.z}, {e.x, e.y, e.z}};
    const std::uint32_t K = axialSampleCount(scene.bake.light_level);
    // With a light domain, keep the polar samples whose rings (all azimuths) meet it, and their
    // neighbours, so that every direction of the domain has both samples it blends.
    const format::LightDomain& dom = scene.bake.domain;
    std::vector<bool> keep(K, dom.type == format::DomainType::Sphere);
    const double step = kPi / double(K - 1);
    auto mark = [&](double theta) {  // the two samples around polar angle theta
      const std::uint32_t k0 = std::min<std::uint32_t>(std::uint32_t(theta / step), K - 2);
      keep[k0] = keep[k0 + 1] = true;
    };
    if (dom.type == format::DomainType::Cone) {
      const double beta = std::acos(std::clamp(double(glm::dot(a, glm::vec3(dom.axis[0], dom.axis[1], dom.axis[2]))), -1.0, 1.0));
      const double alpha = std::acos(std::clamp(double(dom.cos_angle), -1.0, 1.0));
      for (std::uint32_t k = 0; k < K; ++k)  // the ring at theta_k comes within |theta_k - beta| of the cone's axis
        if (std::fabs(step * k - beta) <= alpha + 1e-6) mark(std::min(step * k, kPi - 1e-9)), mark(std::max(0.0, step * k - 1e-9));
    } else if (dom.type == format::DomainType::List) {
      for (const auto& v : dom.directions)
        mark(std::acos(std::clamp(double(glm::dot(a, glm::vec3(v[0], v[1], v[2]))), -1.0, 1.0)));
    }
    for (std::uint32_t k = 0; k < K; ++k) {
      if (!keep[k]) continue;
      const double theta = step * double(k);
      const glm::vec3 d = glm::normalize(float(std::cos(theta)) * a + float(std::sin(theta)) * e);
      plan.lights.push_back(format::LightSample{k, {d.x, d.y, d.z}});
    }
  } else {
    // Adaptive (bake.lights.adaptive): every vertex is a candidate; bakeAdaptive() keeps some.
    plan.adaptive = scene.bake.adaptive.on;
    if (plan.adaptive && scene.bake.light_level < 1)
      throw Error("adaptive light samples start from level 1 and refine down to bake.lights.level; set a level of 1 or more");
    // The vertices of the geodesic triangles that touch the light domain (all of them for the
    // whole sphere), in geodesic order.
    const GeodesicSphere lights(scene.bake.light_level);
    std::vector<bool> keep(lights.vertices().size(), scene.bake.domain.type == format::DomainType::Sphere);
    for (const GeodesicSphere::Face& f : lights.faces())
      if (!keep[f[0]] || !keep[f[1]] || !keep[f[2]])
        if (triangleTouchesDomain(scene.bake.domain, lights.vertices()[f[0]], lights.vertices()[f[1]], lights.vertices()[f[2]]))
          keep[f[0]] = keep[f[1]] = keep[f[2]] = true;
    for (std::uint32_t i = 0; i < lights.vertices().size(); ++i) {
      if (!keep[i]) continue;
      const glm::vec3& d = lights.vertices()[i];
      plan.lights.push_back(format::LightSample{i, {d.x, d.y, d.z}});
    }
  }

  // 5. The pilot pass sizes a volume of radius "auto" from these light samples.
  if (plan.scene.bake.volume.radius_auto) {
    plan.radius_auto = true;
    plan.pilot = runPilot(caster, plan.lights, O, r_b, plan.scene.bake.volume.auto_tolerance,
                      ExitRaySettings{48, scene.bake.max_bounces, scene.bake.fresnel}, plan.threads);
    plan.scene.bake.volume.radius = plan.pilot.radius;
    plan.scene.bake.volume.radius_auto = false;
  }

  return plan;
}

void sealPlan(BakePlan& plan, const Caster& caster) {
  format::AssetHeader& h = plan.header;
  // 7. The medium's attenuation of the light along its path, in the fluence channel (and named in
  //    the header, so that the runtime does not apply it again).
  if (format::cellSets(h) > 1 && plan.scene.has_medium) {
    plan.light_medium = LightPathMedium(plan.scene.medium);
    const glm::vec3 ce = plan.scene.medium.extinction();
    h.light_extinction = {ce.x, ce.y, ce.z};
  }
  // 8. The hash of all that shapes a sample's bytes.
  h.scene_hash = sceneHash(caster.geometry(), plan.scene, h, plan.axis, plan.shell_radii, plan.path.roulette_threshold);
}

format::AssetMetadata BakePlan::metadata(const std::vector<format::LightSample>& samples, const Caster& caster) const {
  format::AssetMetadata meta;
  meta.header = header;
  meta.lights = samples;
  meta.shell_radii = shell_radii;
  meta.domain = header.symmetry == format::Symmetry::Sphere ? format::LightDomain{} : scene.bake.domain;
  meta.axis = axis;
  meta.hierarchy.adaptive = adaptive;
  meta.hierarchy.base_level = adaptive ? 1u : 0u;
  if (caster.geometry().isMesh()) {
    meta.has_mesh = true;
    meta.mesh = toMeshRecord(caster.geometry().report);
  }
  return meta;
}

}  // namespace caustica
