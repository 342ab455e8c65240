// caustica inspect MESH [--normals auto|file|smooth|flat] [--crease-deg D] [--material dielectric|metal]
// caustica inspect MODEL.gltf|.glb [--mesh-report]
// A glTF file: its nodes, each one's material as read and what it becomes (a dielectric or metal
// caster, or not, and why: baker/include/caustica/baker/gltf_scene.h), one JSON object; with
// --mesh-report the mesh report below of the file's merged triangles instead.
// Any other mesh: what the baker makes of the file, as one JSON object: the import (in the isolated importer,
// with its limits), the weld, the topology checks, the orientation repair and the shading
// normals (baker/include/caustica/baker/mesh_topology.h, shading_normals.h). Exit 0 whether or
// not the mesh has problems (they are listed); 2 when it cannot be imported, or with --strict
// when it has any.
#include <cstdio>

#include <algorithm>

#include "caustica/baker/caster_geometry.h"
#include "caustica/baker/error.h"
#include "caustica/baker/gltf_scene.h"
#include "commands.h"
#include "scene_options.h"

namespace caustica::cli {

namespace {

nlohmann::ordered_json vec(const float* v, int n) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (int k = 0; k < n; ++k) a.push_back(v[k]);
  return a;
}

// The glTF listing: per node of the shown scene, its transform, material and what it becomes.
nlohmann::ordered_json gltfListing(const GltfScene& scene) {
  nlohmann::ordered_json j;
  j["file"] = scene.path;
  j["scene"] = scene.scene;
  nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
  int casters = 0;
  for (const GltfNode& n : scene.nodes) {
    nlohmann::ordered_json e;
    e["node"] = n.index;
    e["name"] = n.name;
    e["mesh"] = n.mesh;
    e["translation"] = vec(&n.world[3].x, 3);
    e["scale"] = vec(&n.scale.x, 3);
    const float most = std::max({n.scale.x, n.scale.y, n.scale.z}), least = std::min({n.scale.x, n.scale.y, n.scale.z});
    e["uniform_scale"] = most - least <= 1e-4f * most;
    e["skinned"] = n.skinned;
    e["animated"] = n.animated;
    if (!n.materials.empty()) {
      const GltfMaterial& m = n.materials[0];
      nlohmann::ordered_json mj;
      mj["index"] = m.index;
      mj["name"] = m.name;
      mj["base_colour"] = vec(&m.base_colour.x, 4);
      mj["metallic"] = m.metallic, mj["roughness"] = m.roughness;
      mj["transmission"] = m.transmission, mj["ior"] = m.ior, mj["thickness"] = m.thickness;
      mj["attenuation_distance"] = std::isfinite(m.attenuation_distance) ? nlohmann::ordered_json(m.attenuation_distance) : nlohmann::ordered_json("inf");
      mj["attenuation_colour"] = vec(&m.attenuation_colour.x, 3);
      mj["dispersion"] = m.dispersion;
      mj["textured"] = m.textured;
      e["material"] = mj;
      e["primitives"] = n.materials.size();
    }
    const GltfCasterChoice c = gltfCasterOf(n);
    e["becomes"] = c.kind == GltfCasterChoice::Kind::Dielectric ? "dielectric caster"
                 : c.kind == GltfCasterChoice::Kind::Metal      ? "metal caster"
                 : c.kind == GltfCasterChoice::Kind::Refused    ? "refused"
                                                                : "not a caster";
    e["why"] = c.why;
    if (c.kind == GltfCasterChoice::Kind::Dielectric) {
      e["caster_ior"] = vec(&c.material.ior.x, 3);
      e["caster_absorption_per_m"] = vec(&c.material.absorption.x, 3);
      ++casters;
    } else if (c.kind == GltfCasterChoice::Kind::Metal) {
      e["caster_reflectance"] = vec(&c.material.reflectance.x, 3);
      ++casters;
    }
    nodes.push_back(e);
  }
  j["nodes"] = nodes;
  j["casters"] = casters;
  return j;
}


}  // namespace

Run addInspect(CLI::App& app) {
  struct Options {
    std::string mesh, normals = "auto", material = "dielectric";
    float crease_deg = 30.0f;
    bool mesh_report = false;
    SceneOptions scene_options;
  };
  auto o = std::make_shared<Options>();
  app.add_option("mesh", o->mesh, "mesh file (OBJ, PLY, STL, glTF/GLB, OFF, ... through assimp)")->required();
  app.add_option("--normals", o->normals, "shading normals: auto, file, smooth or flat (scene key caster.normals)")
      ->check(CLI::IsMember({"auto", "file", "smooth", "flat"}));
  app.add_option("--crease-deg", o->crease_deg, "smooth normals: the crease angle (scene key caster.crease_deg)")
      ->check(CLI::Range(0.0f, 180.0f));
  app.add_option("--material", o->material, "what the problems are judged for: dielectric (closed needed) or metal")
      ->check(CLI::IsMember({"dielectric", "metal"}));
  app.add_flag("--mesh-report", o->mesh_report, "glTF files: the mesh report of their merged triangles instead of their nodes");
  o->scene_options.add(app);
  return [o]() {
    if (isGltfPath(o->mesh) && !o->mesh_report) {
      std::printf("%s\n", gltfListing(readGltfScene(o->mesh)).dump().c_str());
      return 0;
    }
    CasterDesc desc;
    desc.shape = CasterDesc::Shape::Mesh;
    desc.mesh_path = o->mesh;
    o->scene_options.apply(desc);
    const NormalsMode mode = o->normals == "file"     ? NormalsMode::File
                             : o->normals == "smooth" ? NormalsMode::Smooth
                             : o->normals == "flat"   ? NormalsMode::Flat
                                                      : NormalsMode::Auto;
    const format::MaterialType material = o->material == "metal" ? format::MaterialType::Metal : format::MaterialType::Dielectric;
    const CasterGeometry g = buildMeshCaster(o->mesh, TransformDesc{}, mode, o->crease_deg, desc.import);
    nlohmann::ordered_json j;
    j["mesh"] = o->mesh;
    j["material"] = o->material;
    const nlohmann::ordered_json report = meshReportJson(g.report, material);
    for (auto it = report.begin(); it != report.end(); ++it) j[it.key()] = it.value();
    j["bounding_centre"] = {g.bound_centre.x, g.bound_centre.y, g.bound_centre.z};
    j["bounding_radius"] = g.bound_radius;
    j["signed_volume"] = signedVolume(g.mesh);
    std::printf("%s\n", j.dump().c_str());
    if (desc.strict_mesh && !meshProblems(g.report, material).empty())
      throw Error("mesh '" + o->mesh + "' fails --strict: " + describeProblems(meshProblems(g.report, material)));
    return 0;
  };
}

}  // namespace caustica::cli
