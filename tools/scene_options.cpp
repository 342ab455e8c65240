#include "scene_options.h"

#include <cmath>
#include <cstdio>

#include "caustica/baker/error.h"

namespace caustica::cli {

void SceneOptions::add(CLI::App& app) {
  app.add_option("--import-memory-gib", import_memory_gib, "memory limit of the mesh importer process (default 4 GiB)")
      ->check(CLI::Range(0.0625, 1024.0));
  app.add_option("--import-seconds", import_seconds, "wall-clock limit of the mesh import (default 60 s)")
      ->check(CLI::Range(0.1, 86400.0));
  app.add_flag("--in-process-import", in_process, "import the mesh in this process (no crash isolation, no limits)");
  app.add_flag("--strict", strict, "any mesh problem for the material is an error (caster.mesh_check \"strict\")");
}

void SceneOptions::apply(CasterDesc& caster) const {
  if (import_memory_gib > 0.0) caster.import.memory_bytes = std::uint64_t(import_memory_gib * double(1ull << 30));
  if (import_seconds > 0.0) caster.import.seconds = import_seconds;
  if (in_process) caster.import.in_process = true;
  if (strict) caster.strict_mesh = true;
}

SceneDesc SceneOptions::load(const std::string& path) const {
  SceneDesc scene = loadScene(path);
  apply(scene.caster);
  return scene;
}

const char* normalsName(NormalsMode mode) {
  switch (mode) {
    case NormalsMode::File: return "file";
    case NormalsMode::Smooth: return "smooth";
    case NormalsMode::Flat: return "flat";
    case NormalsMode::Auto: return "auto";
  }
  return "auto";
}

nlohmann::ordered_json meshReportJson(const MeshReport& r, format::MaterialType material) {
  nlohmann::ordered_json j;
  j["file_vertices"] = r.file_vertices;
  j["file_faces"] = r.file_faces;
  j["vertices"] = r.vertices;
  j["triangles"] = r.triangles;
  j["components"] = r.components;
  j["closed"] = r.closed();
  j["boundary_edges"] = r.boundary_edges;
  j["non_manifold_edges"] = r.non_manifold_edges;
  j["inconsistent_edges"] = r.inconsistent_edges;
  j["flipped_triangles"] = r.flipped_triangles;
  j["degenerate_triangles"] = r.degenerate_triangles;
  j["dropped_faces"] = r.dropped_faces;
  j["file_normals"] = r.file_normals;
  j["normals"] = normalsName(r.normals);
  if (r.normals == NormalsMode::Smooth) j["crease_deg"] = r.crease_deg;
  j["importer_warnings"] = r.importer_warning_count;
  if (!r.importer_warnings.empty()) j["importer_messages"] = r.importer_warnings;
  j["problems"] = meshProblems(r, material);
  return j;
}

void warnAboutMesh(const std::string& mesh_path, const MeshReport& r, format::MaterialType material) {
  const std::vector<std::string> problems = meshProblems(r, material);
  if (problems.empty()) return;
  const bool dielectric = material == format::MaterialType::Dielectric;
  std::fprintf(stderr, "caustica: warning: mesh '%s': %s%s\n", mesh_path.c_str(), describeProblems(problems).c_str(),
               dielectric && !r.closed() ? "; refraction inside/outside is ambiguous where a dielectric is open or "
                                           "non-manifold (caster.mesh_check \"strict\" or --strict makes this an error)"
                                         : "");
}

void addTimeOption(CLI::App& app, double& time) {
  app.add_option("--time", time, "seconds: the instant of a free_form caster's moving perturbations (default: the scene's)");
}

void applyTime(SceneDesc& scene, double time) {
  if (std::isnan(time)) return;
  if (scene.caster.shape != CasterDesc::Shape::FreeForm) throw Error("--time applies to a free_form caster only");
  if (!std::isfinite(time)) throw Error("--time must be finite");
  scene.caster.free_form.time = float(time);
}

}  // namespace caustica::cli
