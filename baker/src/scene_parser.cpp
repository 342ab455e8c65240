// Strict scene-file parser: every key is known, every value checked, every error names its key.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "caustica/baker/error.h"
#include "caustica/baker/gltf_scene.h"
#include "caustica/format/wavefront_layout.h"
#include "caustica/baker/scene.h"
#include "caustica/format/volume_kind.h"
#include "caustica/constants.h"
#include "caustica/format/brick_layout.h"

namespace caustica {
namespace {

using nlohmann::json;

// A JSON object with its dotted path, for messages like "bake.volume.radius must be > 0".
struct Node {
  const json& j;
  std::string path;

  [[noreturn]] void error(const std::string& what) const { throw Error(path + " " + what); }

  Node at(const std::string& key) const {
    return Node{j.at(key), path.empty() ? key : path + "." + key};
  }
  bool has(const char* key) const { return j.contains(key); }

  void onlyKeys(std::initializer_list<const char*> keys) const {
    if (!j.is_object()) error("must be an object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool known = false;
      for (const char* k : keys) known |= it.key() == k;
      if (!known) throw Error("unknown key '" + (path.empty() ? "" : path + ".") + it.key() + "'");
    }
  }

  double number() const {
    if (!j.is_number()) error("must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) error("must be finite");
    return v;
  }
  double positive() const {
    const double v = number();
    if (!(v > 0)) error("must be > 0");
    return v;
  }
  std::uint64_t count(std::uint64_t lo, std::uint64_t hi) const {
    if (!j.is_number_integer()) error("must be an integer");
    if (j.is_number_unsigned() ? false : j.get<std::int64_t>() < 0) error("must be >= " + std::to_string(lo));
    const std::uint64_t v = j.get<std::uint64_t>();
    if (v < lo || v > hi) error("must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  bool boolean() const {
    if (!j.is_boolean()) error("must be true or false");
    return j.get<bool>();
  }
  std::string string() const {
    if (!j.is_string()) error("must be a string");
    return j.get<std::string>();
  }
  // A number (all channels) or an array of three.
  glm::vec3 rgb() const {
    if (j.is_number()) {
      const float v = float(number());
      return glm::vec3(v);
    }
    return vec3();
  }
  glm::vec3 vec3() const {
    if (!j.is_array() || j.size() != 3) error("must be an array of 3 numbers");
    glm::vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = float(Node{j[i], path + "[" + std::to_string(i) + "]"}.number());
    return v;
  }
};

// A material; `base` (a glTF node's material) supplies what the scene does not state, and the
// type when it states none.
MaterialDesc parseMaterial(const Node& n, const MaterialDesc* base = nullptr) {
  MaterialDesc m;
  if (!n.has("type") && base == nullptr) n.error("needs a 'type' (dielectric or metal)");
  const std::string type = n.has("type") ? n.at("type").string() : base->type == format::MaterialType::Metal ? "metal" : "dielectric";
  // The node's own values stay where the type does.
  if (base != nullptr && (type == "metal") == (base->type == format::MaterialType::Metal)) m = *base;
  if (type == "dielectric") {
    n.onlyKeys({"type", "ior", "absorption"});
    m.type = format::MaterialType::Dielectric;
    if (n.has("ior")) m.ior = n.at("ior").rgb();
    for (int c = 0; c < 3; ++c)
      if (!(m.ior[c] > 0)) n.at("ior").error("must be > 0");
    if (n.has("absorption")) m.absorption = n.at("absorption").rgb();
    for (int c = 0; c < 3; ++c)
      if (m.absorption[c] < 0) n.at("absorption").error("must be >= 0");
  } else if (type == "metal") {
    n.onlyKeys({"type", "reflectance"});
    m.type = format::MaterialType::Metal;
    if (n.has("reflectance")) m.reflectance = n.at("reflectance").rgb();
    for (int c = 0; c < 3; ++c)
      if (m.reflectance[c] < 0 || m.reflectance[c] > 1) n.at("reflectance").error("must be in [0, 1]");
  } else {
    n.at("type").error("must be 'dielectric' or 'metal', not '" + type + "'");
  }
  return m;
}

TransformDesc parseTransform(const Node& n) {
  n.onlyKeys({"translate", "rotate_deg", "scale"});
  TransformDesc t;
  if (n.has("translate")) t.translate = n.at("translate").vec3();
  if (n.has("rotate_deg")) t.rotate_deg = n.at("rotate_deg").vec3();
  if (n.has("scale")) t.scale = float(n.at("scale").positive());
  return t;
}

ImportLimits parseImport(const Node& n) {
  n.onlyKeys({"memory_gib", "seconds", "isolation"});
  ImportLimits l;
  if (n.has("memory_gib")) {
    const double gib = n.at("memory_gib").positive();
    if (gib < 0.0625 || gib > 1024.0) n.at("memory_gib").error("must be in [0.0625, 1024]");
    l.memory_bytes = std::uint64_t(gib * double(1ull << 30));
  }
  if (n.has("seconds")) {
    l.seconds = n.at("seconds").positive();
    if (l.seconds > 86400.0) n.at("seconds").error("must be <= 86400");
  }
  if (n.has("isolation")) {
    const std::string iso = n.at("isolation").string();
    if (iso != "process" && iso != "in_process") n.at("isolation").error("must be 'process' or 'in_process'");
    l.in_process = iso == "in_process";
  }
  return l;
}

std::array<float, 3> unitVector(const Node& n);

// shape "free_form" (free_form.h): a base quadric, the patch's box and its perturbations.
FreeFormDesc parseFreeForm(const Node& s) {
  s.onlyKeys({"type", "base", "bounds", "perturbations", "time", "interior"});
  FreeFormDesc f;
  if (!s.has("base")) s.error("needs a 'base' (plane, sphere or quadric)");
  const Node base = s.at("base");
  if (!base.j.is_object() || !base.has("type")) base.error("needs a 'type' (plane, sphere or quadric)");
  const std::string type = base.at("type").string();
  bool auto_bounds = false;
  glm::vec3 sphere_centre(0.0f);
  float sphere_radius = 0.0f;
  if (type == "plane") {
    // F = n . (x - p): inside below the plane (the side n points away from).
    base.onlyKeys({"type", "point", "normal"});
    if (!base.has("point") || !base.has("normal")) base.error("needs 'point' and 'normal'");
    const std::array<float, 3> nn = unitVector(base.at("normal"));
    f.b = glm::vec3(nn[0], nn[1], nn[2]);
    f.c = -glm::dot(f.b, base.at("point").vec3());
  } else if (type == "sphere") {
    // F = |x - c|^2 - r^2.
    base.onlyKeys({"type", "centre", "radius"});
    if (!base.has("radius")) base.error("needs 'radius'");
    sphere_centre = base.has("centre") ? base.at("centre").vec3() : glm::vec3(0.0f);
    sphere_radius = float(base.at("radius").positive());
    f.A = glm::mat3(1.0f);
    f.b = -2.0f * sphere_centre;
    f.c = glm::dot(sphere_centre, sphere_centre) - sphere_radius * sphere_radius;
    auto_bounds = true;
  } else if (type == "quadric") {
    base.onlyKeys({"type", "A", "b", "c"});
    if (!base.has("A")) base.error("needs 'A' (3 rows of 3 numbers)");
    const Node a = base.at("A");
    if (!a.j.is_array() || a.j.size() != 3) a.error("must be 3 rows of 3 numbers");
    for (int r = 0; r < 3; ++r) {
      const glm::vec3 row = Node{a.j[std::size_t(r)], a.path + "[" + std::to_string(r) + "]"}.vec3();
      for (int k = 0; k < 3; ++k) f.A[k][r] = row[k];
    }
    f.A = 0.5f * (f.A + glm::transpose(f.A));  // x^T A x sees only the symmetric part
    if (base.has("b")) f.b = base.at("b").vec3();
    if (base.has("c")) f.c = float(base.at("c").number());
  } else {
    base.at("type").error("must be 'plane', 'sphere' or 'quadric', not '" + type + "'");
  }
  if (s.has("perturbations")) {
    const Node list = s.at("perturbations");
    if (!list.j.is_array()) list.error("must be an array");
    if (list.j.size() > 4096) list.error("holds more than 4096 perturbations");
    for (std::size_t i = 0; i < list.j.size(); ++i) {
      const Node q{list.j[i], list.path + "[" + std::to_string(i) + "]"};
      q.onlyKeys({"centre", "radius", "amplitude", "velocity", "frequency", "phase"});
      if (!q.has("centre") || !q.has("radius") || !q.has("amplitude")) q.error("needs 'centre', 'radius' and 'amplitude'");
      Perturbation p;
      p.centre = q.at("centre").vec3();
      p.radius = float(q.at("radius").positive());
      p.amplitude = float(q.at("amplitude").number());
      if (q.has("velocity")) p.velocity = q.at("velocity").vec3();
      if (q.has("frequency")) p.frequency = float(q.at("frequency").number());
      if (q.has("phase")) p.phase = float(q.at("phase").number());
      f.perturbations.push_back(p);
    }
  }
  if (s.has("time")) f.time = float(s.at("time").number());
  f.open_interior = type == "plane";
  if (s.has("interior")) {
    const std::string interior = s.at("interior").string();
    if (interior != "open" && interior != "solid") s.at("interior").error("must be 'open' or 'solid', not '" + interior + "'");
    f.open_interior = interior == "open";
  }
  if (s.has("bounds")) {
    const Node b = s.at("bounds");
    b.onlyKeys({"min", "max"});
    if (!b.has("min") || !b.has("max")) b.error("needs 'min' and 'max'");
    f.bounds_min = b.at("min").vec3();
    f.bounds_max = b.at("max").vec3();
    for (int a = 0; a < 3; ++a)
      if (!(f.bounds_min[a] < f.bounds_max[a])) b.at("max").error("must be above 'min' on every axis");
  } else if (auto_bounds) {
    // A sphere base: F' >= 0 wherever |x - c|^2 >= r^2 + the positive amplitudes, so the surface
    // lies within that radius.
    float grow = 0.0f;
    for (const Perturbation& p : f.perturbations) grow += std::fabs(p.amplitude);
    const float r = std::sqrt(sphere_radius * sphere_radius + grow) * (grow > 0.0f ? 1.001f : 1.0f);
    f.bounds_min = sphere_centre - glm::vec3(r);
    f.bounds_max = sphere_centre + glm::vec3(r);
    f.bound_centre = sphere_centre, f.bound_radius = r;
  } else {
    s.error("needs 'bounds' {min, max}: the patch's box (a " + type + " base is unbounded)");
  }
  return f;
}

std::string resolvePath(const Node& n, const std::string& base_dir) {
  const std::string file = n.string();
  if (file.empty()) n.error("is empty");
  const std::filesystem::path p(file);
  return p.is_absolute() ? file : (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

CasterDesc parseCaster(const Node& n, const std::string& base_dir) {
  n.onlyKeys({"shape", "mesh", "gltf", "node", "transform", "material", "normals", "crease_deg", "mesh_check", "import"});
  CasterDesc c;
  if (int(n.has("shape")) + int(n.has("mesh")) + int(n.has("gltf")) != 1) n.error("needs exactly one of 'shape', 'mesh' and 'gltf'");
  if (n.has("node") && !n.has("gltf")) n.at("node").error("names a node of a 'gltf' file");
  if (n.has("gltf")) {
    // A glTF node (gltf_scene.h): its primitives, world transform and material, which
    // caster.material may override field by field.
    if (!n.has("node")) n.error("needs the 'node' of the glTF file to bake (its name, or \"#N\" for node N)");
    if (n.has("transform")) n.at("transform").error("does not apply to a glTF node (its world transform in the file places it)");
    const GltfScene file = readGltfScene(resolvePath(n.at("gltf"), base_dir));
    const GltfNode& node = findGltfNode(file, n.at("node").string());
    const bool typed = n.has("material") && n.at("material").has("type");
    c = gltfCaster(file, node, typed);
    if (n.has("material")) c.material = parseMaterial(n.at("material"), &c.material);
  } else if (n.has("shape")) {
    const Node s = n.at("shape");
    if (!s.j.is_object() || !s.has("type")) s.error("needs a 'type' (sphere or free_form)");
    const std::string type = s.at("type").string();
    if (type == "sphere") {
      s.onlyKeys({"type", "radius"});
      c.shape = CasterDesc::Shape::Sphere;
      if (s.has("radius")) c.sphere_radius = float(s.at("radius").positive());
    } else if (type == "free_form") {
      c.shape = CasterDesc::Shape::FreeForm;
      c.free_form = parseFreeForm(s);
      if (n.has("transform")) n.at("transform").error("does not apply to a free_form shape (give it in scene coordinates)");
    } else {
      s.at("type").error("must be 'sphere' or 'free_form', not '" + type + "'");
    }
    for (const char* key : {"normals", "crease_deg", "mesh_check", "import"})
      if (n.has(key)) n.at(key).error("applies to a mesh caster only");
  } else {
    c.shape = CasterDesc::Shape::Mesh;
    c.mesh_path = resolvePath(n.at("mesh"), base_dir);
  }
  if (n.has("normals")) {
    const std::string mode = n.at("normals").string();
    if (mode == "file") c.normals = NormalsMode::File;
    else if (mode == "smooth") c.normals = NormalsMode::Smooth;
    else if (mode == "flat") c.normals = NormalsMode::Flat;
    else if (mode == "auto") c.normals = NormalsMode::Auto;
    else n.at("normals").error("must be 'auto', 'file', 'smooth' or 'flat', not '" + mode + "'");
  }
  if (n.has("crease_deg")) {
    const double deg = n.at("crease_deg").number();
    if (!(deg >= 0.0 && deg <= 180.0)) n.at("crease_deg").error("must be in [0, 180]");
    c.crease_deg = float(deg);
  }
  if (n.has("mesh_check")) {
    const std::string check = n.at("mesh_check").string();
    if (check != "warn" && check != "strict") n.at("mesh_check").error("must be 'warn' or 'strict'");
    c.strict_mesh = check == "strict";
  }
  if (n.has("import")) c.import = parseImport(n.at("import"));
  if (n.has("transform")) c.transform = parseTransform(n.at("transform"));
  if (n.has("material") && !n.has("gltf")) c.material = parseMaterial(n.at("material"));
  return c;
}

VolumeDesc parseVolume(const Node& n) {
  VolumeDesc v;
  if (!n.has("type")) n.error("needs a 'type' (grid, shells, vdb or wavefront)");
  // One threshold used to mean two things (pilot sizing, vdb pruning); name the new keys.
  if (n.has("tolerance"))
    n.at("tolerance").error("is gone: it meant two things; use 'auto_tolerance' (E/E0 that sizes \"radius\": \"auto\", "
                            "default 0.1) or, for vdb volumes, 'prune' (E/E0 below which voxels are dropped, default 1e-3)");
  const std::string type = n.at("type").string();
  if (type == "grid") {
    n.onlyKeys({"type", "resolution", "radius", "encoding", "sh_order", "auto_tolerance", "fluence"});
    v.type = format::VolumeType::Grid;
    if (n.has("resolution")) v.resolution = std::uint32_t(n.at("resolution").count(1, format::kMaxGridResolution));
  } else if (type == "shells") {
    n.onlyKeys({"type", "shells", "level", "radius", "encoding", "sh_order", "auto_tolerance", "fluence"});
    v.type = format::VolumeType::Shells;
    if (n.has("shells")) v.shells = std::uint32_t(n.at("shells").count(1, format::kMaxShells));
    if (n.has("level")) v.level = std::uint32_t(n.at("level").count(0, format::kMaxShellLevel));
  } else if (type == "vdb") {
    n.onlyKeys({"type", "voxel", "radius", "auto_tolerance", "prune", "half", "encoding", "coarsen", "levels", "fluence"});
    v.type = format::VolumeType::Sparse;
    if (n.has("voxel")) {
      v.voxel = float(n.at("voxel").positive());
      if (v.voxel < 1e-3f) n.at("voxel").error("must be >= 0.001 (in units of the caster's bounding radius)");
    }
    if (n.has("half") && n.has("encoding")) n.error("give 'half' or 'encoding', not both");
    if (n.has("half")) v.encoding = n.at("half").boolean() ? format::Encoding::HalfRgbOct16 : format::Encoding::Float32RgbOct16;
    if (n.has("coarsen")) {
      v.coarsen = float(n.at("coarsen").number());
      if (!(v.coarsen >= 0.0f && v.coarsen <= 1.0f)) n.at("coarsen").error("must be in [0, 1]");
    }
    if (n.has("levels")) v.levels = std::uint32_t(n.at("levels").count(1, format::kMaxLodLevels));
    if (n.has("prune")) v.prune = float(n.at("prune").positive());
  } else if (type == "wavefront") {
    n.onlyKeys({"type", "rays", "radius", "encoding", "auto_tolerance", "sheets", "derivatives", "derivative_step_deg", "compact_precision"});
    v.type = format::VolumeType::Wavefront;
    if (n.has("rays")) v.rays = std::uint32_t(n.at("rays").count(8, format::kMaxWavefrontRays));
    if (n.has("sheets")) v.sheets = std::uint32_t(n.at("sheets").count(1, format::kMaxSheets));
    if (n.has("derivatives")) v.derivatives = n.at("derivatives").boolean();
    if (n.has("derivative_step_deg")) {
      v.derivative_step_deg = float(n.at("derivative_step_deg").positive());
      if (v.derivative_step_deg > 20.0f) n.at("derivative_step_deg").error("must be in (0, 20]");
    }
    if (n.has("encoding") && n.at("encoding").string() == "rgb9e5")
      n.at("encoding").error("must be 'float', 'half' or 'compact' for a wavefront (rays need more than shared exponents)");
    if (n.has("compact_precision")) {
      if (!n.has("encoding") || n.at("encoding").string() != "compact") n.at("compact_precision").error("needs \"encoding\": \"compact\"");
      const Node& q = n.at("compact_precision");
      // A preset ("exact", the default; "coarse"), or the steps themselves (format/wavefront_compact.h).
      if (q.j.is_string()) {
        const std::string preset = q.string();
        if (preset == "exact") v.compact = format::kDefaultCompactPrecision;
        else if (preset == "coarse") v.compact = format::kCoarseCompactPrecision;
        else q.error("must be 'exact', 'coarse' or an object of steps, not '" + preset + "'");
      } else {
        q.onlyKeys({"position_shift", "direction_shift", "ghost_position_shift", "ghost_direction_shift", "transmittance_step", "dx_step",
                    "dw_step", "derivative_relative_step"});
        format::CompactPrecision& c = v.compact;
        auto shift = [&](const char* key, std::uint8_t& out) {
          if (q.has(key)) out = std::uint8_t(q.at(key).count(0, 15));
        };
        auto step = [&](const char* key, float& out) {
          if (q.has(key)) out = float(q.at(key).positive());
        };
        shift("position_shift", c.position_shift), shift("direction_shift", c.direction_shift);
        shift("ghost_position_shift", c.ghost_position_shift), shift("ghost_direction_shift", c.ghost_direction_shift);
        step("transmittance_step", c.transmittance_step), step("dx_step", c.dx_step), step("dw_step", c.dw_step);
        step("derivative_relative_step", c.derivative_relative_step);
      }
    }
  } else {
    n.at("type").error("must be 'grid', 'shells', 'vdb' or 'wavefront', not '" + type + "'");
  }
  if (n.has("encoding")) {
    const std::string e = n.at("encoding").string();
    if (e == "float") v.encoding = format::Encoding::Float32RgbOct16;
    else if (e == "half") v.encoding = format::Encoding::HalfRgbOct16;
    else if (e == "rgb9e5") v.encoding = format::Encoding::Rgb9e5Oct16;
    else if (e == "compact" && v.type == format::VolumeType::Wavefront) v.encoding = format::Encoding::CompactWave;
    else if (e == "compact") n.at("encoding").error("'compact' is for wavefront volumes; a grid, shells or vdb takes 'float', 'half' or 'rgb9e5'");
    else if (e == "sh" && (v.type == format::VolumeType::Grid || v.type == format::VolumeType::Shells))
      v.encoding = format::Encoding::HarmonicHalf, v.harmonic_order = 4;
    else if (e == "sh") n.at("encoding").error("'sh' (spherical harmonics over light directions) is for grid and shells volumes");
    else n.at("encoding").error("must be 'float', 'half', 'rgb9e5', (grid, shells) 'sh' or (wavefront) 'compact', not '" + e + "'");
  }
  if (n.has("sh_order")) {
    if (v.encoding != format::Encoding::HarmonicHalf) n.at("sh_order").error("needs \"encoding\": \"sh\"");
    v.harmonic_order = std::uint32_t(n.at("sh_order").count(1, format::kMaxHarmonicOrder));
  }
  if (n.has("auto_tolerance")) v.auto_tolerance = float(n.at("auto_tolerance").positive());
  if (n.has("radius")) {
    if (n.at("radius").j.is_string()) {
      if (n.at("radius").string() != "auto") n.at("radius").error("must be a number or 'auto'");
      v.radius_auto = true;
    } else {
      v.radius = float(n.at("radius").positive());
      if (v.radius > 1000) n.at("radius").error("must be <= 1000");
    }
  }
  if (n.has("auto_tolerance") && !v.radius_auto) n.at("auto_tolerance").error("needs \"radius\": \"auto\"");
  if (n.has("fluence")) v.fluence = n.at("fluence").boolean();
  if (v.fluence && v.encoding == format::Encoding::HarmonicHalf)
    n.at("fluence").error("is not stored by the 'sh' encoding (its fit is of the irradiance only)");
  return v;
}

std::array<float, 3> unitVector(const Node& n) {
  const glm::vec3 v = n.vec3();
  const float len = glm::length(v);
  if (!(len > 0.0f)) n.error("must be a non-zero vector");
  return {v.x / len, v.y / len, v.z / len};
}

// sphere | hemisphere {up} | cone {axis, angle_deg} | list {directions}.
format::LightDomain parseDomain(const Node& d) {
  format::LightDomain dom;
  if (!d.has("type")) d.error("needs a 'type' (sphere, hemisphere, cone or list)");
  const std::string type = d.at("type").string();
  if (type == "sphere") {
    d.onlyKeys({"type"});
  } else if (type == "hemisphere") {
    d.onlyKeys({"type", "up"});
    dom.type = format::DomainType::Cone;
    dom.axis = d.has("up") ? unitVector(d.at("up")) : std::array<float, 3>{0, 0, 1};
    dom.cos_angle = 0.0f;
  } else if (type == "cone") {
    d.onlyKeys({"type", "axis", "angle_deg"});
    if (!d.has("axis") || !d.has("angle_deg")) d.error("needs 'axis' and 'angle_deg'");
    dom.type = format::DomainType::Cone;
    dom.axis = unitVector(d.at("axis"));
    const double angle = d.at("angle_deg").positive();
    if (angle > 180.0) d.at("angle_deg").error("must be in (0, 180]");
    dom.cos_angle = float(std::cos(angle * kPi / 180.0));
  } else if (type == "list") {
    d.onlyKeys({"type", "directions"});
    if (!d.has("directions") || !d.at("directions").j.is_array() || d.at("directions").j.empty())
      d.error("needs a non-empty 'directions' array");
    dom.type = format::DomainType::List;
    const Node list = d.at("directions");
    for (std::size_t k = 0; k < list.j.size(); ++k)
      dom.directions.push_back(unitVector(Node{list.j[k], list.path + "[" + std::to_string(k) + "]"}));
  } else {
    d.at("type").error("must be sphere, hemisphere, cone or list, not '" + type + "'");
  }
  return dom;
}

BakeDesc parseBake(const Node& n) {
  n.onlyKeys({"lights", "volume", "photons", "max_bounces", "fresnel", "seed", "symmetry"});
  BakeDesc b;
  if (n.has("lights")) {
    const Node l = n.at("lights");
    l.onlyKeys({"level", "domain", "adaptive"});
    if (l.has("level")) b.light_level = std::uint32_t(l.at("level").count(0, format::kMaxLightLevel));
    if (l.has("domain")) b.domain = parseDomain(l.at("domain"));
    if (l.has("adaptive")) {
      const Node a = l.at("adaptive");
      a.onlyKeys({"tolerance", "budget_mb"});
      b.adaptive.on = true;
      if (a.has("tolerance")) {
        b.adaptive.tolerance = float(a.at("tolerance").positive());
        if (b.adaptive.tolerance >= 10.0f) a.at("tolerance").error("must be in (0, 10) (a relative L1 error)");
      }
      if (a.has("budget_mb")) b.adaptive.budget_mb = a.at("budget_mb").positive();
      // The whole sphere restricts nothing; any other domain is refused.
      if (b.domain.type != format::DomainType::Sphere) a.error("cannot be combined with a light domain yet; bake the whole sphere adaptively, or a domain uniformly");
    }
  }
  if (n.has("volume")) b.volume = parseVolume(n.at("volume"));
  if (n.has("photons")) b.photons = n.at("photons").count(1, 100000000000ull);
  if (n.has("max_bounces")) b.max_bounces = std::uint32_t(n.at("max_bounces").count(1, 1000));
  if (n.has("fresnel")) b.fresnel = n.at("fresnel").boolean();
  if (n.has("seed")) b.seed = n.at("seed").count(0, ~0ull);
  if (n.has("symmetry")) {
    b.symmetry = n.at("symmetry").string();
    if (b.symmetry != "auto" && b.symmetry != "none" && b.symmetry != "sphere" && b.symmetry != "axial")
      n.at("symmetry").error("must be 'auto', 'sphere', 'axial' or 'none'");
  }
  return b;
}

}  // namespace

glm::mat4 TransformDesc::matrix() const {
  if (has_matrix) return world_from_mesh;
  glm::mat4 m = glm::translate(glm::mat4(1.0f), translate);
  m = glm::rotate(m, glm::radians(rotate_deg.z), glm::vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(rotate_deg.y), glm::vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(rotate_deg.x), glm::vec3(1, 0, 0));
  return glm::scale(m, glm::vec3(scale));
}

namespace {

// "medium": a homogeneous single-scattering medium (medium.h).
Medium parseMediumNode(const Node& n) {
  n.onlyKeys({"scattering", "absorption", "g", "region"});
  Medium m;
  if (!n.has("scattering")) n.error("needs 'scattering' (per metre, a number or [r, g, b])");
  m.scattering = n.at("scattering").rgb();
  if (n.has("absorption")) m.absorption = n.at("absorption").rgb();
  for (int c = 0; c < 3; ++c) {
    if (!(m.scattering[c] >= 0.0f)) n.at("scattering").error("must be >= 0");
    if (!(m.absorption[c] >= 0.0f)) n.at("absorption").error("must be >= 0");
  }
  if (n.has("g")) {
    m.g = float(n.at("g").number());
    if (!(m.g > -1.0f && m.g < 1.0f)) n.at("g").error("must be in (-1, 1)");
  }
  if (n.has("region")) {
    const Node r = n.at("region");
    if (!r.j.is_object() || !r.has("type")) r.error("needs a 'type' (everywhere, box or below)");
    const std::string type = r.at("type").string();
    if (type == "everywhere") {
      r.onlyKeys({"type"});
    } else if (type == "box") {
      r.onlyKeys({"type", "min", "max"});
      if (!r.has("min") || !r.has("max")) r.error("needs 'min' and 'max'");
      m.region.type = MediumRegion::Type::Box;
      m.region.min = r.at("min").vec3();
      m.region.max = r.at("max").vec3();
      for (int a = 0; a < 3; ++a)
        if (!(m.region.min[a] < m.region.max[a])) r.at("max").error("must be above 'min' on every axis");
    } else if (type == "below") {
      r.onlyKeys({"type", "point", "normal"});
      if (!r.has("point") || !r.has("normal")) r.error("needs 'point' and 'normal'");
      m.region.type = MediumRegion::Type::Below;
      m.region.point = r.at("point").vec3();
      const std::array<float, 3> up = unitVector(r.at("normal"));
      m.region.normal = glm::vec3(up[0], up[1], up[2]);
    } else {
      r.at("type").error("must be 'everywhere', 'box' or 'below', not '" + type + "'");
    }
  }
  return m;
}

json parseJson(const std::string& json_text) {
  try {
    return json::parse(json_text);
  } catch (const json::exception& e) {  // parse errors, and numbers too large for a double
    std::string what = e.what();
    throw Error("malformed JSON: " + what.substr(what.find(']') + 2));
  }
}

}  // namespace

Medium parseMedium(const std::string& json_text) {
  const json j = parseJson(json_text);
  return parseMediumNode(Node{j, "medium"});
}

BakeDesc parseBakeSettings(const std::string& json_text) {
  const json j = parseJson(json_text);
  return parseBake(Node{j, "bake"});
}

SceneDesc parseScene(const std::string& json_text, const std::string& base_dir) {
  const json j = parseJson(json_text);
  const Node root{j, ""};
  root.onlyKeys({"caster", "bake", "medium"});
  if (!root.has("caster")) throw Error("scene needs a 'caster'");
  SceneDesc scene;
  scene.caster = parseCaster(root.at("caster"), base_dir);
  if (root.has("bake")) scene.bake = parseBake(root.at("bake"));
  if (root.has("medium")) {
    scene.has_medium = true;
    scene.medium = parseMediumNode(root.at("medium"));
    // A scene with a medium bakes the fluence it scatters, unless its volume says otherwise.
    const json* volume = j.contains("bake") && j["bake"].contains("volume") ? &j["bake"]["volume"] : nullptr;
    if (format::volumeCarriesFluence(scene.bake.volume.type) && (volume == nullptr || !volume->contains("fluence")) &&
        scene.bake.volume.encoding != format::Encoding::HarmonicHalf)
      scene.bake.volume.fluence = true;
  }
  if (scene.bake.volume.fluence && !format::volumeCarriesFluence(scene.bake.volume.type))
    throw Error("bake.volume.fluence is for grid, shells and vdb volumes (a wavefront's beams are the light)");
  return scene;
}

SceneDesc loadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open scene file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return parseScene(text.str(), std::filesystem::path(path).parent_path().string());
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

}  // namespace caustica
