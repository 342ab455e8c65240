// The runtime's thread-safety promise (runtime.h: "lookups from any thread"; payloads verified on
// first use), held under contention: for each asset given (one of every kind: grid, vdb, shells,
// wavefront), opened with PayloadVerification::OnFirstUse and shared by every thread,
//   - three threads each prepare their own frames for a set of lights, in an order of their own,
//     and look up points one by one and in batches (and, for a wavefront, take the frame's beams
//     and make the frame's light map of a square behind the caster, as a plane and as a UV-mapped
//     mesh of that square, each thread its own map objects: wavefront_light_map.h's and
//     wavefront_mesh_light_map.h's "one map serves one frame at a time", many maps at once; and
//     build the frame's point index, its steps on this thread and a helper at once, and look up
//     the points through it: wavefront_point_index.h's steps "on any thread");
//   - a fourth prepares frames for a light that moves on every call and looks up one point each;
// so that the first use of every light sample, and its checksum, races between threads. Every
// result must equal, to the bit, what one thread gets from the same asset opened alone with every
// payload verified up front. Built into the test suite (ctest Concurrency.RuntimeStress) and,
// by `./run.sh test --tsan`, under ThreadSanitizer, which must report nothing.
//   runtime_stress ASSET...
// Prints one line per asset and "N passed, M failed"; exit 1 on any failure.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "caustica/receiver_plane.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_light_map.h"
#include "caustica/wavefront_mesh_light_map.h"
#include "caustica/wavefront_point_index.h"

namespace {

using caustica::CausticAsset;
using caustica::CausticFrame;

constexpr int kLights = 12;       // light directions every worker prepares
constexpr int kPoints = 512;      // receiver points per light
constexpr int kWorkers = 3;       // threads that check results
constexpr int kRounds = 3;        // passes of each worker over its lights

glm::vec3 lightDirection(int k) {  // spread over the sphere, none on a sample (golden spiral)
  const float z = 1.0f - 2.0f * (float(k) + 0.5f) / float(kLights), r = std::sqrt(1.0f - z * z);
  const float phi = 2.39996323f * float(k) + 0.3f;
  return glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// The asset's pose: rotated, moved and scaled, so that every frame's transforms are non-trivial.
glm::mat4 pose() {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f, -1.0f, 2.0f));
  m = glm::rotate(m, 0.7f, glm::normalize(glm::vec3(1.0f, 2.0f, 0.5f)));
  return glm::scale(m, glm::vec3(1.25f));
}

// Receiver points behind the caster along light k (in the caustic), with normals facing the light.
void receivers(int k, std::vector<glm::vec3>& p, std::vector<glm::vec3>& n) {
  const glm::mat4 P = pose();
  const glm::vec3 L = lightDirection(k), centre(P * glm::vec4(0, 0, 0, 1));
  p.resize(kPoints), n.resize(kPoints);
  for (int i = 0; i < kPoints; ++i) {
    const float a = 0.61803398f * float(i), d = 1.4f + 1.6f * float(i % 16) / 16.0f, r = 0.9f * std::sqrt(float(i) / kPoints);
    const glm::vec3 u = glm::normalize(glm::cross(L, std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0)));
    const glm::vec3 v = glm::cross(L, u);
    p[std::size_t(i)] = centre - 1.25f * d * L + 1.25f * r * (std::cos(6.2831853f * a) * u + std::sin(6.2831853f * a) * v);
    n[std::size_t(i)] = L;
  }
}

struct Expected {
  std::vector<std::vector<glm::vec3>> single, batch;  // per light, per point
  std::vector<std::size_t> beams;                     // wavefront: frameBeams' count per light
  std::vector<std::vector<glm::vec3>> maps;           // wavefront: the light map per light
  std::vector<std::vector<glm::vec3>> mesh_maps;      // wavefront: the mesh's light map per light
  std::vector<std::vector<glm::vec3>> indexed;        // wavefront: the point index's lookups per light
};

// The frame's point index, its steps split between the calling thread (even steps) and a helper
// (odd ones), then its lookups of the points: empty when a step fails.
std::vector<glm::vec3> indexLookups(caustica::WavefrontPointIndex& index, const CausticAsset& a, const CausticFrame& f,
                                    const std::vector<glm::vec3>& p, const std::vector<glm::vec3>& n) {
  const int steps = index.begin(a, f);
  if (steps < 0) return {};
  std::vector<char> built(std::size_t(steps), 0);
  std::thread helper([&] {
    for (int i = 1; i < steps; i += 2) built[std::size_t(i)] = index.buildStep(i) ? 1 : 0;
  });
  for (int i = 0; i < steps; i += 2) built[std::size_t(i)] = index.buildStep(i) ? 1 : 0;
  helper.join();
  for (char b : built)
    if (b == 0) return {};
  if (!index.finish()) return {};
  std::vector<glm::vec3> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) out[i] = index.lookup(p[i], n[i]);
  return out;
}

// A begun light map's steps on the calling thread (a plane's or a mesh's): its 32^2 image, or
// empty when a step fails.
template <class Map>
std::vector<glm::vec3> mapSteps(Map& map) {
  for (int s = 0; s < map.sampleSteps(); ++s)
    if (!map.addSample(s)) return {};
  if (!map.bin()) return {};
  std::vector<glm::vec3> image(32 * 32);
  for (int b = 0; b < map.bands(); ++b) map.splatBand(b, image.data());
  return image;
}

// Light k's map (32^2) of a square 2.5 units behind the posed caster, facing the light; its
// steps on the calling thread. Empty when a step fails.
std::vector<glm::vec3> lightMap(caustica::WavefrontLightMap& map, const CausticAsset& a, const CausticFrame& f, int k) {
  const glm::vec3 L = lightDirection(k), centre(pose() * glm::vec4(0, 0, 0, 1));
  caustica::ReceiverPlane plane;
  const glm::vec3 up = std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  if (!caustica::ReceiverPlane::make(centre - 2.5f * L, L, up, 1.5f, 32, plane) || !map.begin(a, f, plane)) return {};
  return mapSteps(map);
}

// The same square as a UV-mapped mesh of 4 x 4 quads (32 triangles, texel (i, j) on pixel (i,
// j) of the plane's map), its light map through its steps on the calling thread.
std::vector<glm::vec3> meshLightMap(caustica::WavefrontMeshLightMap& map, const CausticAsset& a, const CausticFrame& f, int k) {
  const glm::vec3 L = lightDirection(k), centre(pose() * glm::vec4(0, 0, 0, 1));
  caustica::ReceiverPlane plane;
  const glm::vec3 up = std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  if (!caustica::ReceiverPlane::make(centre - 2.5f * L, L, up, 1.5f, 32, plane)) return {};
  constexpr int kCuts = 4;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec2> uvs;
  std::vector<std::uint32_t> indices;
  for (int y = 0; y <= kCuts; ++y)
    for (int x = 0; x <= kCuts; ++x) {
      const float s = float(x) / kCuts, t = float(y) / kCuts;
      positions.push_back(plane.centre + plane.extent * ((2.0f * s - 1.0f) * plane.right + (1.0f - 2.0f * t) * plane.up));
      uvs.emplace_back(s, t);
    }
  for (int y = 0; y < kCuts; ++y)
    for (int x = 0; x < kCuts; ++x) {
      const std::uint32_t c = std::uint32_t(y * (kCuts + 1) + x), b = c + kCuts + 1;
      indices.insert(indices.end(), {c, b, b + 1, c, b + 1, c + 1});
    }
  const caustica::ReceiverMesh mesh{positions.data(), uvs.data(), positions.size(), indices.data(), indices.size() / 3};
  if (map.begin(a, f, mesh, 32) != caustica::WavefrontMeshLightMap::Begin::Ok) return {};
  return mapSteps(map);
}

bool sameBits(const glm::vec3& a, const glm::vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// What one thread gets, every payload verified up front.
bool expectedOf(const std::string& path, Expected& e, bool& wavefront) {
  CausticAsset a;
  if (!a.openFile(path).ok()) return false;
  wavefront = a.header().volume_type == caustica::format::VolumeType::Wavefront;
  std::vector<glm::vec3> p, n;
  for (int k = 0; k < kLights; ++k) {
    receivers(k, p, n);
    const CausticFrame f = a.prepare(lightDirection(k), pose());
    if (!f.valid) return false;
    e.single.emplace_back(kPoints), e.batch.emplace_back(kPoints);
    for (int i = 0; i < kPoints; ++i) e.single.back()[std::size_t(i)] = a.lookup(f, p[std::size_t(i)], n[std::size_t(i)]);
    a.lookupBatch(f, p.data(), n.data(), e.batch.back().data(), kPoints);
    std::vector<caustica::WaveBeam> beams;
    if (wavefront && !a.frameBlendedBeams(f, beams)) return false;
    e.beams.push_back(beams.size());
    caustica::WavefrontLightMap map;
    e.maps.push_back(wavefront ? lightMap(map, a, f, k) : std::vector<glm::vec3>());
    if (wavefront && e.maps.back().empty()) return false;
    caustica::WavefrontMeshLightMap mesh_map;
    e.mesh_maps.push_back(wavefront ? meshLightMap(mesh_map, a, f, k) : std::vector<glm::vec3>());
    if (wavefront && e.mesh_maps.back().empty()) return false;
    caustica::WavefrontPointIndex index;
    e.indexed.push_back(wavefront ? indexLookups(index, a, f, p, n) : std::vector<glm::vec3>());
    if (wavefront && e.indexed.back().empty()) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: runtime_stress ASSET...\n");
    return 2;
  }
  int passed = 0, failed = 0;
  for (int arg = 1; arg < argc; ++arg) {
    const std::string path = argv[arg];
    Expected e;
    bool wavefront = false;
    if (!expectedOf(path, e, wavefront)) {
      std::printf("FAIL %s: cannot open or prepare it\n", path.c_str());
      ++failed;
      continue;
    }
    std::size_t lit = 0, lit_texels = 0, lit_mesh_texels = 0, lit_indexed = 0;
    for (const auto& light : e.indexed)
      for (const glm::vec3& v : light) lit_indexed += v.x > 0.0f;
    for (const auto& light : e.single)
      for (const glm::vec3& v : light) lit += v.x > 0.0f;
    for (const auto& map : e.maps)
      for (const glm::vec3& v : map) lit_texels += v.x > 0.0f;
    for (const auto& map : e.mesh_maps)
      for (const glm::vec3& v : map) lit_mesh_texels += v.x > 0.0f;
    CausticAsset shared;
    caustica::OpenOptions lazy;
    lazy.verify = caustica::PayloadVerification::OnFirstUse;
    if (!shared.openFile(path, lazy).ok()) {
      std::printf("FAIL %s: cannot open it with verification on first use\n", path.c_str());
      ++failed;
      continue;
    }
    std::atomic<int> mismatches{0}, invalid{0};
    std::atomic<bool> stop{false};
    std::vector<std::thread> threads;
    for (int t = 0; t < kWorkers; ++t)
      threads.emplace_back([&, t] {
        std::vector<glm::vec3> p, n, out(kPoints);
        std::vector<caustica::WaveBeam> beams;
        caustica::WavefrontLightMap map;  // this thread's, reused from light to light
        caustica::WavefrontMeshLightMap mesh_map;
        caustica::WavefrontPointIndex index;
        for (int round = 0; round < kRounds; ++round)
          for (int j = 0; j < kLights; ++j) {
            const int k = (j * (2 * t + 1) + t + round) % kLights;  // each thread its own order
            receivers(k, p, n);
            const CausticFrame f = shared.prepare(lightDirection(k), pose());
            if (!f.valid) {
              ++invalid;
              continue;
            }
            for (int i = 0; i < kPoints; ++i)
              if (!sameBits(shared.lookup(f, p[std::size_t(i)], n[std::size_t(i)]), e.single[std::size_t(k)][std::size_t(i)])) ++mismatches;
            shared.lookupBatch(f, p.data(), n.data(), out.data(), kPoints);
            for (int i = 0; i < kPoints; ++i)
              if (!sameBits(out[std::size_t(i)], e.batch[std::size_t(k)][std::size_t(i)])) ++mismatches;
            if (wavefront) {
              beams.clear();
              if (!shared.frameBlendedBeams(f, beams) || beams.size() != e.beams[std::size_t(k)]) ++mismatches;
              const std::vector<glm::vec3> image = lightMap(map, shared, f, k);
              const std::vector<glm::vec3>& want = e.maps[std::size_t(k)];
              if (image.size() != want.size()) ++mismatches;
              for (std::size_t i = 0; i < image.size() && i < want.size(); ++i)
                if (!sameBits(image[i], want[i])) ++mismatches;
              const std::vector<glm::vec3> mesh_image = meshLightMap(mesh_map, shared, f, k);
              const std::vector<glm::vec3>& mesh_want = e.mesh_maps[std::size_t(k)];
              if (mesh_image.size() != mesh_want.size()) ++mismatches;
              for (std::size_t i = 0; i < mesh_image.size() && i < mesh_want.size(); ++i)
                if (!sameBits(mesh_image[i], mesh_want[i])) ++mismatches;
              const std::vector<glm::vec3> indexed = indexLookups(index, shared, f, p, n);
              const std::vector<glm::vec3>& indexed_want = e.indexed[std::size_t(k)];
              if (indexed.size() != indexed_want.size()) ++mismatches;
              for (std::size_t i = 0; i < indexed.size() && i < indexed_want.size(); ++i)
                if (!sameBits(indexed[i], indexed_want[i])) ++mismatches;
            }
          }
      });
    // The moving light: a new direction every frame, a lookup each, until the workers finish.
    threads.emplace_back([&] {
      std::vector<glm::vec3> p, n;
      receivers(0, p, n);
      for (int frame = 0; !stop.load(std::memory_order_relaxed); ++frame) {
        const float t = 0.0137f * float(frame);
        const glm::vec3 L = glm::normalize(glm::vec3(std::cos(t), 0.4f * std::sin(3.0f * t), std::sin(t)));
        const CausticFrame f = shared.prepare(L, pose());
        if (!f.valid) ++invalid;
        (void)shared.lookup(f, p[std::size_t(frame % kPoints)], n[std::size_t(frame % kPoints)]);
      }
    });
    for (int t = 0; t < kWorkers; ++t) threads[std::size_t(t)].join();
    stop = true;
    threads.back().join();
    const bool ok = mismatches == 0 && invalid == 0 && lit > 0 && (!wavefront || (lit_texels > 0 && lit_mesh_texels > 0 && lit_indexed > 0));
    std::printf("%s %s: %d threads x %d lights x %d points (%zu lit; %zu lit light-map texels, %zu on the mesh; %zu lit through the index), "
                "%d mismatches, %d invalid frames\n",
                ok ? "ok" : "FAIL", path.c_str(), kWorkers + 1, kLights, kPoints, lit, lit_texels, lit_mesh_texels, lit_indexed, mismatches.load(),
                invalid.load());
    ok ? ++passed : ++failed;
  }
  std::printf("%d passed, %d failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}
