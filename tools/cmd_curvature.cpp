// caustica curvature MESH -o OUT.txt: one line "H K" per vertex, in the input file's vertex
// order (for OBJ, the order of its `v` lines; other formats in assimp's order), from normal rays
// over each vertex's one-ring (paper 000 §6). "nan nan" where a vertex has no triplet. Normals
// are the file's when it gives one per vertex, else the average of the adjacent face normals.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "caustica/baker/caster_geometry.h"
#include "caustica/baker/input_error.h"
#include "caustica/baker/obj_reader.h"
#include "caustica/live/curvature.h"
#include "commands.h"

namespace caustica::cli {

Run addCurvature(CLI::App& app) {
  struct Options {
    std::string mesh, output;
  };
  auto o = std::make_shared<Options>();
  app.add_option("mesh", o->mesh, "mesh file (OBJ keeps its vertex order)")->required();
  app.add_option("-o,--output", o->output, "text file: one 'H K' line per vertex")->required();
  return [o]() {
    OrderedMesh m;
    std::string ext = std::filesystem::path(o->mesh).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".obj") {
      m = readObjInFileOrder(o->mesh);
    } else {
      const TriangleMesh t = loadMesh(o->mesh);
      for (const glm::vec3& p : t.positions) m.positions.emplace_back(p);
      m.triangles = t.triangles;
    }
    if (m.normals.empty()) m.normals = live::averagedFaceNormals(m.positions, m.triangles);
    const std::vector<live::VertexCurvature> c = live::normalRayCurvature(m.positions, m.normals, m.triangles);
    const std::string tmp = o->output + ".partial";
    {
      std::ofstream out(tmp);
      char line[64];
      for (const live::VertexCurvature& v : c) {
        if (v.valid) std::snprintf(line, sizeof line, "%.9g %.9g\n", v.H, v.K);
        else std::snprintf(line, sizeof line, "nan nan\n");
        out << line;
      }
      if (!out) throw InputError("cannot write '" + o->output + "'");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, o->output, ec);
    if (ec) throw InputError("cannot rename to '" + o->output + "': " + ec.message());
    return 0;
  };
}

}  // namespace caustica::cli
