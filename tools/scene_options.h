#pragma once
// What every command that loads a scene shares: the import limits and the strict mesh check as
// command-line overrides of the scene's caster.import and caster.mesh_check, and the mesh report
// (mesh_topology.h) as JSON and as a warning.
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "caustica/baker/mesh_topology.h"
#include "caustica/baker/scene.h"
#include "caustica/format/volume_kind.h"  // volumeTypeName

namespace caustica::cli {

struct SceneOptions {
  double import_memory_gib = 0.0;  // 0: the scene's (default 4 GiB)
  double import_seconds = 0.0;     // 0: the scene's (default 60 s)
  bool in_process = false;
  bool strict = false;

  // Registers --import-memory-gib, --import-seconds, --in-process-import and --strict.
  void add(CLI::App& app);
  // Applies the overrides to a caster description.
  void apply(CasterDesc& caster) const;
  // Loads the scene file and applies the overrides.
  [[nodiscard]] SceneDesc load(const std::string& path) const;
};

// The report as one JSON object (the keys of `caustica inspect` and `caustica info`'s "mesh").
[[nodiscard]] nlohmann::ordered_json meshReportJson(const MeshReport& report, format::MaterialType material);

// One line on stderr when the mesh has problems for its material (an open or non-manifold
// dielectric, broken faces); nothing otherwise.
void warnAboutMesh(const std::string& mesh_path, const MeshReport& report, format::MaterialType material);

// --time T: the instant of a free_form caster's moving perturbations (its shape's "time").
void addTimeOption(CLI::App& app, double& time);
// Sets the scene's free_form time when `time` was given (not NaN); Error for another caster.
void applyTime(SceneDesc& scene, double time);

[[nodiscard]] const char* normalsName(NormalsMode mode);

}  // namespace caustica::cli
