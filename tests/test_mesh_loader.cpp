// Meshes as users bring them: assimp formats (OBJ, PLY, glTF), the isolated importer and its
// limits, the weld and topology report, orientation repair, shading normals.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include <glm/geometric.hpp>

#include "caustica/baker/baker.h"
#include "caustica/baker/caster_geometry.h"
#include "caustica/baker/error.h"
#include "caustica/baker/mesh_import.h"
#include "caustica/baker/mesh_topology.h"
#include "caustica/baker/shading_normals.h"
#include "caustica/geodesic_sphere.h"

namespace caustica {
namespace {

std::string temp(const std::string& name) { return "/tmp/caustica_mesh_" + std::to_string(::getpid()) + "_" + name; }

// A regular tetrahedron, wound clockwise (inward) on purpose: the loader must flip it.
const float kTet[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
const unsigned kTetInward[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};

void checkTetrahedron(const std::string& path) {
  CasterDesc d;
  d.shape = CasterDesc::Shape::Mesh;
  d.mesh_path = path;
  d.transform.translate = glm::vec3(10, 0, 0);
  const CasterGeometry g = buildCaster(d);
  ASSERT_EQ(g.mesh.triangles.size(), 4u);
  EXPECT_GT(signedVolume(g.mesh), 0.0) << "outward orientation";
  EXPECT_NEAR(g.bound_centre.x, 10.0f, 1e-5f);
  EXPECT_NEAR(g.bound_radius, std::sqrt(3.0f), 1e-5f);
  for (const glm::vec3& n : g.mesh.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
}

TEST(MeshLoader, ObjWithoutNormals) {
  const std::string p = temp("tet.obj");
  std::ofstream f(p);
  for (auto& v : kTet) f << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (auto& t : kTetInward) f << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  f.close();
  checkTetrahedron(p);
  std::remove(p.c_str());
}

TEST(MeshLoader, AsciiPly) {
  const std::string p = temp("tet.ply");
  std::ofstream f(p);
  f << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  for (auto& v : kTet) f << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (auto& t : kTetInward) f << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  f.close();
  checkTetrahedron(p);
  std::remove(p.c_str());
}

std::string base64(const unsigned char* data, std::size_t n) {
  static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < n; i += 3) {
    const unsigned v = unsigned(data[i]) << 16 | (i + 1 < n ? unsigned(data[i + 1]) << 8 : 0) | (i + 2 < n ? data[i + 2] : 0);
    out += tbl[(v >> 18) & 63];
    out += tbl[(v >> 12) & 63];
    out += i + 1 < n ? tbl[(v >> 6) & 63] : '=';
    out += i + 2 < n ? tbl[v & 63] : '=';
  }
  return out;
}

TEST(MeshLoader, Gltf) {
  unsigned char buffer[48 + 24];
  std::memcpy(buffer, kTet, 48);
  std::uint16_t idx[12];
  for (int t = 0; t < 4; ++t)
    for (int k = 0; k < 3; ++k) idx[3 * t + k] = std::uint16_t(kTetInward[t][k]);
  std::memcpy(buffer + 48, idx, 24);
  const std::string p = temp("tet.gltf");
  std::ofstream f(p);
  f << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "buffers": [{"byteLength": 72, "uri": "data:application/octet-stream;base64,)"
    << base64(buffer, 72) << R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, -1], "max": [1, 1, 1]},
                {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}]})";
  f.close();
  checkTetrahedron(p);
  std::remove(p.c_str());
}

TEST(MeshLoader, RejectsMissingFile) {
  EXPECT_THROW((void)importMesh("/nonexistent/mesh.obj"), Error);
}

std::string loadError(const std::string& path) {
  try {
    (void)importMesh(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Debian's assimp aborts on an internal assertion for this OFF file (it announces two faces and
// holds one, garbled); the import runs in a child process, so the bake gets an error instead.
TEST(MeshLoader, ImporterAbortBecomesAnError) {
  const std::string dir = std::string(CAUSTICA_SOURCE_DIR) + "/tests/data/malformed/";
  const std::string e = loadError(dir + "assert_triangulate.off");
  EXPECT_NE(e.find("crashed the importer"), std::string::npos) << e;
  EXPECT_NE(e.find("assert_triangulate.off"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << "one line: " << e;
  // The process survives and still imports good meshes after a crashed child.
  EXPECT_GT(importMesh(std::string(CAUSTICA_SAMPLES) + "/meshes/cube.obj").triangles.size(), 0u);
}

// --- The importer process and its limits -------------------------------------------------------

// Sets an environment variable for one scope.
struct ScopedEnv {
  std::string name;
  ScopedEnv(const char* n, const std::string& value) : name(n) { ::setenv(n, value.c_str(), 1); }
  ~ScopedEnv() { ::unsetenv(name.c_str()); }
};

Error::Kind errorKind(const std::function<void()>& f, std::string* message = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (message) *message = e.what();
    return e.kind();
  }
  ADD_FAILURE() << "no error";
  return Error::Kind::Input;
}

TEST(MeshImport, AWallClockLimitStopsAnImporterThatHangs) {
  // An importer that never answers: the deadline kills it and says so.
  const std::string script = temp("hang.sh");
  {
    std::ofstream f(script);
    f << "#!/bin/sh\nexec sleep 30\n";
  }
  ASSERT_EQ(::chmod(script.c_str(), 0755), 0);
  const ScopedEnv env("CAUSTICA_IMPORTER", script);
  ImportLimits limits;
  limits.seconds = 0.5;
  std::string message;
  // The deadline's own error (a Limit naming it) is the proof that it, and not the script's end
  // 30 s later, stopped the import; how long that took is a benchmark's business.
  EXPECT_EQ(errorKind([&] { (void)importMesh(std::string(CAUSTICA_SAMPLES) + "/meshes/cube.obj", limits); }, &message),
            Error::Kind::Limit);
  EXPECT_NE(message.find("took longer than 0.5 s"), std::string::npos) << message;
  std::remove(script.c_str());
}

TEST(MeshImport, AMemoryLimitEndsAnImportThatAllocatesWithoutEnd) {
  // assimp's OutOfMemory.off announces 353535235358 vertices: without a limit the importer grows
  // past a gigabyte in seconds and never ends.
  const std::string path = "/usr/share/assimp/models/invalid/OutOfMemory.off";
  if (!std::ifstream(path)) GTEST_SKIP() << "assimp-testmodels NOT INSTALLED (./run.sh installs it): " << path;
  std::string message;
  const Error::Kind kind = errorKind([&] { (void)importMesh(path); }, &message);
  EXPECT_EQ(kind, Error::Kind::Limit) << message;
  EXPECT_NE(message.find("needs more than 4 GiB"), std::string::npos) << message;
}

TEST(MeshImport, InProcessWhenAskedAndAMissingImporterIsAnError) {
  const std::string cube = std::string(CAUSTICA_SAMPLES) + "/meshes/cube.obj";
  ImportLimits here;
  here.in_process = true;
  const RawMesh a = importMesh(cube, here), b = importMesh(cube);
  EXPECT_EQ(a.triangles.size(), 12u);
  EXPECT_EQ(a.positions, b.positions);  // the same import, in this process or the importer's
  const ScopedEnv env("CAUSTICA_IMPORTER", "/nonexistent/caustica-import");
  std::string message;
  EXPECT_EQ(errorKind([&] { (void)importMesh(cube); }, &message), Error::Kind::Io);
  EXPECT_NE(message.find("cannot start the mesh importer"), std::string::npos) << message;
  EXPECT_EQ(importMesh(cube, here).triangles.size(), 12u);  // in process needs no importer
}

// The baker builds its caster once and runs the pilot pass of "radius": "auto" on it: one import.
TEST(MeshImport, ABakeImportsItsMeshOnceWithThePilotPass) {
  const std::string real = findImporter(), count = temp("imports.txt"), script = temp("counting_importer.sh");
  ASSERT_FALSE(real.empty());
  {
    std::ofstream f(script);
    f << "#!/bin/sh\necho import >> " << count << "\nexec " << real << " \"$@\"\n";
  }
  ASSERT_EQ(::chmod(script.c_str(), 0755), 0);
  const ScopedEnv env("CAUSTICA_IMPORTER", script);
  SceneDesc scene;
  scene.caster.shape = CasterDesc::Shape::Mesh;
  scene.caster.mesh_path = std::string(CAUSTICA_SAMPLES) + "/meshes/cube.obj";
  scene.bake.light_level = 0;
  scene.bake.volume.resolution = 8;
  scene.bake.volume.radius_auto = true;
  const Baker baker(scene, BakeOptions{0, 1000});
  ASSERT_NE(baker.pilot(), nullptr);
  std::ifstream in(count);
  int imports = 0;
  for (std::string line; std::getline(in, line);) imports += line == "import";
  EXPECT_EQ(imports, 1);
  std::remove(count.c_str());
  std::remove(script.c_str());
}

TEST(MeshImport, TheWireFormatRefusesTruncatedAnswers) {
  RawMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  m.warnings = {"a warning"};
  std::string bytes;
  encodeRawMesh(m, bytes);
  RawMesh back;
  ASSERT_TRUE(decodeRawMesh(bytes, back));
  EXPECT_EQ(back.positions, m.positions);
  EXPECT_EQ(back.warnings, m.warnings);
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) EXPECT_FALSE(decodeRawMesh(bytes.substr(0, cut), back)) << cut;
  m.triangles = {{0, 1, 3}};  // an index past the vertices
  encodeRawMesh(m, bytes);
  EXPECT_FALSE(decodeRawMesh(bytes, back));
}

// --- Topology: what the report counts ----------------------------------------------------------

// A unit cube as 12 triangles over 8 corners, wound outwards; `split` gives every triangle its own
// three vertices (as STL does), `drop_face` leaves one square open, `flip_face` winds one inwards.
RawMesh cubeSoup(bool split, int drop_face = -1, int flip_face = -1) {
  static const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  RawMesh m;
  std::vector<glm::vec3> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1));
  if (!split) m.positions = corners;
  for (int q = 0; q < 6; ++q) {
    if (q == drop_face) continue;
    for (const auto& tri : {std::array<int, 3>{quads[q][0], quads[q][1], quads[q][2]}, std::array<int, 3>{quads[q][0], quads[q][2], quads[q][3]}}) {
      glm::uvec3 t(tri[0], tri[1], tri[2]);
      if (q == flip_face) std::swap(t.y, t.z);
      if (split) {
        const auto base = std::uint32_t(m.positions.size());
        for (int k = 0; k < 3; ++k) m.positions.push_back(corners[std::size_t(t[k])]);
        t = glm::uvec3(base, base + 1, base + 2);
      }
      m.triangles.push_back(t);
    }
  }
  return m;
}

double volumeOf(const WeldedMesh& w) {
  double v = 0;
  for (const glm::uvec3& t : w.triangles)
    v += glm::dot(glm::dvec3(w.positions[t.x]), glm::cross(glm::dvec3(w.positions[t.y]), glm::dvec3(w.positions[t.z]))) / 6.0;
  return v;
}

TEST(MeshTopology, WeldsATriangleSoupIntoAClosedCube) {
  const WeldedMesh w = weldAndCheck(cubeSoup(true));
  EXPECT_EQ(w.report.file_vertices, 36u);
  EXPECT_EQ(w.report.vertices, 8u);
  EXPECT_EQ(w.report.triangles, 12u);
  EXPECT_TRUE(w.report.closed());
  EXPECT_EQ(w.report.components, 1u);
  EXPECT_EQ(w.report.inconsistent_edges + w.report.flipped_triangles + w.report.degenerate_triangles, 0u);
  EXPECT_TRUE(meshProblems(w.report, format::MaterialType::Dielectric).empty());
  EXPECT_NEAR(volumeOf(w), 1.0, 1e-6);
}

TEST(MeshTopology, CountsOpenNonManifoldDegenerateAndInconsistentEdges) {
  // One square missing: its 4 edges are boundaries.
  const WeldedMesh open = weldAndCheck(cubeSoup(true, 2));
  EXPECT_EQ(open.report.boundary_edges, 4u);
  EXPECT_FALSE(open.report.closed());
  // One square wound inwards: its 4 outer edges run the way their neighbours do; the repair turns
  // its 2 triangles back and the cube is outward again.
  const WeldedMesh flipped = weldAndCheck(cubeSoup(false, -1, 3));
  EXPECT_EQ(flipped.report.inconsistent_edges, 4u);
  EXPECT_EQ(flipped.report.flipped_triangles, 2u);
  EXPECT_NEAR(volumeOf(flipped), 1.0, 1e-6);
  // A fin on an edge (a third triangle on it) and a sliver of zero area.
  RawMesh fin = cubeSoup(false);
  fin.positions.emplace_back(0.5f, -1.0f, 0.0f);
  fin.triangles.emplace_back(0, 1, 8);                // shares the edge (0, 1) with two cube faces
  fin.positions.emplace_back(2.0f, 0.0f, 0.0f);
  fin.triangles.emplace_back(0, 1, 9);                // collinear: zero area
  fin.triangles.emplace_back(3, 3, 5);                // two corners the same vertex
  const WeldedMesh f = weldAndCheck(fin);
  EXPECT_EQ(f.report.non_manifold_edges, 1u);
  EXPECT_EQ(f.report.degenerate_triangles, 2u);
  EXPECT_EQ(f.report.boundary_edges, 2u);  // the fin's two free edges
  const auto problems = meshProblems(f.report, format::MaterialType::Dielectric);
  EXPECT_EQ(problems.size(), 3u) << describeProblems(problems);
  // A metal reflects from either side: open or non-manifold is no problem for it.
  EXPECT_TRUE(meshProblems(f.report, format::MaterialType::Metal).empty());
  EXPECT_TRUE(meshProblems(open.report, format::MaterialType::Metal).empty());
}

TEST(MeshTopology, TurnsAnInwardMeshOutAndKeepsAHollowShellsCavity) {
  // The whole cube wound inwards: every triangle turned.
  RawMesh inward = cubeSoup(false);
  for (glm::uvec3& t : inward.triangles) std::swap(t.y, t.z);
  const WeldedMesh w = weldAndCheck(inward);
  EXPECT_EQ(w.report.flipped_triangles, 12u);
  EXPECT_EQ(w.report.inconsistent_edges, 0u);
  EXPECT_NEAR(volumeOf(w), 1.0, 1e-6);
  // A hollow glass: the outer cube outwards, a smaller inner cube facing its cavity (inwards).
  // Each piece is consistent as it is, and the whole has positive volume: nothing turns.
  RawMesh hollow = cubeSoup(false);
  RawMesh inner = cubeSoup(false);
  const auto base = std::uint32_t(hollow.positions.size());
  for (const glm::vec3& p : inner.positions) hollow.positions.push_back(0.25f + 0.5f * p);
  for (glm::uvec3 t : inner.triangles) hollow.triangles.emplace_back(base + t.x, base + t.z, base + t.y);
  const WeldedMesh h = weldAndCheck(hollow);
  EXPECT_EQ(h.report.components, 2u);
  EXPECT_EQ(h.report.flipped_triangles, 0u);
  EXPECT_NEAR(volumeOf(h), 1.0 - 0.125, 1e-6);
}

// --- Shading normals ----------------------------------------------------------------------------

// A geodesic sphere of radius 1 as a flat-shaded export: every triangle its own three vertices,
// each with the triangle's normal (what STL and many PLY/OBJ exports hold).
RawMesh facetedSphere(std::uint32_t level) {
  const GeodesicSphere g(level);
  RawMesh m;
  for (const GeodesicSphere::Face& f : g.faces()) {
    const glm::vec3 a = g.vertices()[f[0]], b = g.vertices()[f[1]], c = g.vertices()[f[2]];
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    const auto base = std::uint32_t(m.positions.size());
    for (const glm::vec3& p : {a, b, c}) m.positions.push_back(p), m.normals.push_back(n);
    m.triangles.emplace_back(base, base + 1, base + 2);
  }
  return m;
}

TriangleMesh shade(const RawMesh& raw, NormalsMode mode, float crease, MeshReport& report) {
  WeldedMesh w = weldAndCheck(raw);
  w.report.file_normals = classifyFileNormals(raw, w);
  report = w.report;
  return shadeMesh(w, raw.normals, mode, crease, report);
}

// The largest angle (rad) between a vertex normal and the sphere's radial direction there.
double worstRadialAngle(const TriangleMesh& m) {
  double worst = 0;
  for (std::size_t v = 0; v < m.positions.size(); ++v)
    worst = std::max(worst, glm::length(glm::cross(glm::dvec3(glm::normalize(m.positions[v])), glm::dvec3(m.normals[v]))));
  return std::asin(std::min(1.0, worst));
}

TEST(ShadingNormals, AFlatShadedSphereIsSmoothedByDefaultAndFacetedWhenAsked) {
  const RawMesh raw = facetedSphere(3);  // 1280 triangles, 642 distinct positions
  MeshReport r;
  const TriangleMesh smooth = shade(raw, NormalsMode::Auto, 30.0f, r);
  EXPECT_EQ(r.file_normals, "per_face");
  EXPECT_EQ(r.normals, NormalsMode::Smooth);  // auto: the file's normals are per face
  // One normal per position (no seam), within 0.5 degree of the radial direction: the angle-
  // weighted mean of a geodesic vertex's 5 or 6 faces (measured 0.30 degrees at level 3).
  EXPECT_EQ(smooth.positions.size(), 642u);
  std::printf("faceted sphere, level 3: smooth normals within %.3f degrees of radial\n", worstRadialAngle(smooth) * 180.0 / 3.14159265);
  EXPECT_LT(worstRadialAngle(smooth), 0.5 * 3.14159 / 180.0);
  // "file" keeps the file's faceting; "flat" is the geometry's own: each triangle its vertices.
  for (NormalsMode mode : {NormalsMode::File, NormalsMode::Flat}) {
    const TriangleMesh faceted = shade(raw, mode, 30.0f, r);
    EXPECT_EQ(r.normals, mode);
    EXPECT_EQ(faceted.positions.size(), 3u * 1280u);
    EXPECT_GT(worstRadialAngle(faceted), 3.0 * 3.14159 / 180.0);  // a face normal is degrees off radial
    std::set<std::uint32_t> patches(faceted.patch.begin(), faceted.patch.end());
    EXPECT_EQ(patches.size(), 1280u);  // every facet a patch of its own: the live mode splits its beams there
  }
  EXPECT_EQ(std::set<std::uint32_t>(smooth.patch.begin(), smooth.patch.end()).size(), 1u);
}

TEST(ShadingNormals, TheCreaseKeepsACubeFlatAndAWideCreaseRoundsIt) {
  const RawMesh raw = cubeSoup(true);
  MeshReport r;
  const TriangleMesh sharp = shade(raw, NormalsMode::Auto, 30.0f, r);  // no normals in the file: smooth
  EXPECT_EQ(r.file_normals, "none");
  EXPECT_EQ(r.normals, NormalsMode::Smooth);
  EXPECT_EQ(sharp.positions.size(), 24u);  // 90-degree edges are sharp: 3 normals per corner
  for (const glm::vec3& n : sharp.normals) EXPECT_NEAR(std::max({std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)}), 1.0f, 1e-6f);
  EXPECT_EQ(std::set<std::uint32_t>(sharp.patch.begin(), sharp.patch.end()).size(), 6u);
  const TriangleMesh round = shade(raw, NormalsMode::Smooth, 100.0f, r);  // every edge smooth
  EXPECT_EQ(round.positions.size(), 8u);
  for (std::size_t v = 0; v < 8; ++v) {
    const glm::vec3 diagonal = glm::normalize(round.positions[v] - glm::vec3(0.5f));
    EXPECT_GT(glm::dot(round.normals[v], diagonal), 1.0f - 1e-5f);  // equal angles at every corner
  }
}

TEST(ShadingNormals, SmoothNormalsAreContinuousAcrossEverySmoothEdge) {
  // Two triangles sharing a smooth edge share its two vertices (one normal each), so the
  // interpolated normal cannot jump there: on the faceted sphere every edge is smooth at 30 deg.
  MeshReport r;
  const TriangleMesh m = shade(facetedSphere(2), NormalsMode::Smooth, 30.0f, r);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[k], t[(k + 1) % 3])];
  for (const auto& [edge, count] : edges) EXPECT_EQ(count, 2) << "an edge split by its normals";
}

TEST(MeshReport, StrictMakesAnOpenDielectricAnErrorButNotAnOpenMetal) {
  const std::string path = temp("open_box.obj");
  {
    std::ofstream f(path);
    f << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
         "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\n";  // no -x face
  }
  CasterDesc d;
  d.shape = CasterDesc::Shape::Mesh;
  d.mesh_path = path;
  const CasterGeometry warn = buildCaster(d);  // by default: built, the report says what is wrong
  EXPECT_EQ(warn.report.boundary_edges, 4u);
  d.strict_mesh = true;
  std::string message;
  EXPECT_EQ(errorKind([&] { (void)buildCaster(d); }, &message), Error::Kind::Input);
  EXPECT_NE(message.find("4 boundary edges"), std::string::npos) << message;
  EXPECT_NE(message.find("strict"), std::string::npos) << message;
  d.material.type = format::MaterialType::Metal;
  EXPECT_NO_THROW((void)buildCaster(d));
  std::remove(path.c_str());
}

}  // namespace
}  // namespace caustica
