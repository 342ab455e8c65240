// caustica curvature MESH -o OUT.txt: one line "H K" per vertex, in the input file's vertex
// order (for OBJ, the order of its `v` lines; other formats in assimp's order), from normal rays
// over each vertex's one-ring ([000] §6). "nan nan" where a vertex has no triplet. Normals
// are the file's when it gives one per vertex, else the average of the adjacent face normals.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "caustica/baker/caster_geometry.h"
#include "caustica/baker/error.h"
#include "caustica/baker/obj_reader.h"
#include "caustica/live/curvature.h"
#include "caustica/baker/mesh_import.h"
#include "caustica/baker/mesh_topology.h"
#include "caustica/live/vulkan_live.h"
#include "commands.h"
#include "text_file.h"
#include "image_io.h"
#include "receiver_options.h"

namespace caustica::cli {
namespace {

void writeCurvatureImage(const std::string& mesh_path, const std::string& out, const std::string& camera, int width) {
  CasterDesc desc;
  desc.shape = CasterDesc::Shape::Mesh;
  desc.mesh_path = mesh_path;
  const CasterGeometry g = buildCaster(desc);
  live::VulkanLive gpu;
  gpu.initMesh(g);
  glm::vec3 eye = g.bound_centre + g.bound_radius * glm::vec3(1.6f, 1.2f, 2.2f), target = g.bound_centre;
  float fov = 40.0f;
  if (!camera.empty()) {
    const std::vector<float> c = parseNumbers(camera, 7, "--camera");
    eye = glm::vec3(c[0], c[1], c[2]), target = glm::vec3(c[3], c[4], c[5]), fov = c[6];
  }
  Image img;
  img.width = width;
  img.height = width * 3 / 4;
  img.pixels = gpu.curvatureImage(eye, target, fov, img.width, img.height);
  std::string ext = std::filesystem::path(out).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") {
    // Mean curvature, blue (negative) - white - red (positive), scaled to the 98th percentile |H|.
    std::vector<float> mags;
    for (const glm::vec3& p : img.pixels)
      if (p.z > 0) mags.push_back(std::fabs(p.x));
    std::sort(mags.begin(), mags.end());
    const float scale = mags.empty() ? 1.0f : std::max(1e-12f, mags[mags.size() * 98 / 100]);
    for (glm::vec3& p : img.pixels) {
      if (p.z == 0) {
        p = glm::vec3(0.1f);
        continue;
      }
      const float v = std::clamp(p.x / scale, -1.0f, 1.0f);
      p = v >= 0 ? glm::vec3(1.0f, 1.0f - v, 1.0f - v) : glm::vec3(1.0f + v, 1.0f + v, 1.0f);
    }
    writePicture(out, img);
  } else {
    writeImage(out, img, {{"source", mesh_path}, {"command", "curvature"}, {"channels", "H, K, mask"}});
  }
}

}  // namespace

Run addCurvature(CLI::App& app) {
  struct Options {
    std::string mesh, output, image, camera;
    int width = 512;
  };
  auto o = std::make_shared<Options>();
  app.add_option("mesh", o->mesh, "mesh file (OBJ keeps its vertex order)")->required();
  app.add_option("-o,--output", o->output, "text file: one 'H K' line per vertex");
  app.add_option("--image", o->image,
                 "image-space curvature on the GPU (Vulkan): .exr (R = H, G = K, B = mask) or .png (H, blue-white-red)");
  app.add_option("--camera", o->camera, "EX,EY,EZ,TX,TY,TZ,FOV for --image (default: a view of the whole mesh)");
  app.add_option("--width", o->width, "--image width (height 3/4 of it)")->check(CLI::Range(8, 8192));
  return [o]() {
    if (o->output.empty() && o->image.empty()) throw Error("give -o OUT.txt and/or --image OUT.exr");
    if (!o->image.empty()) writeCurvatureImage(o->mesh, o->image, o->camera, o->width);
    if (o->output.empty()) return 0;
    OrderedMesh m;
    std::string ext = std::filesystem::path(o->mesh).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".obj") {
      m = readObjInFileOrder(o->mesh);
    } else {
      // Other formats: welded positions in the importer's order (mesh_topology.h), no normals.
      const WeldedMesh t = weldAndCheck(importMesh(o->mesh));
      for (const glm::vec3& p : t.positions) m.positions.emplace_back(p);
      m.triangles = t.triangles;
    }
    if (m.normals.empty()) m.normals = live::averagedFaceNormals(m.positions, m.triangles);
    const std::vector<live::VertexCurvature> c = live::normalRayCurvature(m.positions, m.normals, m.triangles);
    std::string text;
    char line[64];
    for (const live::VertexCurvature& v : c) {
      if (v.valid) std::snprintf(line, sizeof line, "%.9g %.9g\n", v.H, v.K);
      else std::snprintf(line, sizeof line, "nan nan\n");
      text += line;
    }
    writeTextFile(o->output, text);
    return 0;
  };
}

}  // namespace caustica::cli
