// Adaptive light samples (docs/DESIGN.md "Adaptive light samples"; scene key
// bake.lights.adaptive): light samples where the caustic changes.
//
// The samples are vertices of the geodesic sphere of the finest level; the hierarchy is implied by
// which vertices are samples (format/asset.h LightHierarchy): a face is split exactly when its three
// edge midpoints are samples. Starting from every vertex of level 1, each round traces the edge
// midpoints of the leaves not yet tested and compares, on probe receivers, the caustic of the
// traced midpoint with the blend the lookup would make there (the edge's two samples, rotated,
// half and half). A leaf is split when one of its midpoints is off by more than the tolerance,
// coarse levels first and, within a level, the worst first while a byte budget lasts. Then leaves are split until no leaf has a vertex of two levels finer on an
// edge (neighbours within one level), which keeps the lookup's triangulation of every leaf
// continuous with its neighbours'.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "caustica/internal/asset_view.h"
#include "caustica/baker/baker.h"
#include "caustica/baker/error.h"
#include "caustica/geodesic_sphere.h"
#include "caustica/receiver_plane.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_lookup.h"
#include "caustica/wavefront_splat.h"

namespace caustica {
namespace {

using Face = GeodesicSphere::Face;

// A face of the hierarchy: its level and index there.
struct FaceRef {
  std::uint32_t level, face;
};

// The hierarchy a set of sample vertices implies.
class ImpliedHierarchy {
 public:
  ImpliedHierarchy(const GeodesicSphere& sphere, const std::vector<bool>& sample) : sphere_(sphere), sample_(sample) {}

  [[nodiscard]] bool split(const FaceRef& f) const {
    if (f.level >= sphere_.level()) return false;
    const Face& m = sphere_.midpoints(f.level, f.face);
    return sample_[m[0]] && sample_[m[1]] && sample_[m[2]];
  }

  // Every leaf, depth first from the 20 base faces.
  [[nodiscard]] std::vector<FaceRef> leaves() const {
    std::vector<FaceRef> out, stack;
    for (std::uint32_t f = 0; f < 20; ++f) stack.push_back({0, f});
    while (!stack.empty()) {
      const FaceRef f = stack.back();
      stack.pop_back();
      if (!split(f)) {
        out.push_back(f);
        continue;
      }
      for (std::uint32_t c = 0; c < 4; ++c) stack.push_back({f.level + 1, 4 * f.face + c});
    }
    return out;
  }

  // True when an edge of leaf f holds a vertex two levels finer: the midpoint of one of the
  // halves of an edge. Edge e (0: v0 v1, 1: v1 v2, 2: v2 v0) is halved by edge e of children e
  // and e + 1 (mod 3) (geodesic_sphere.cpp: the corner children keep the parent's edge order).
  [[nodiscard]] bool unbalanced(const FaceRef& f) const {
    if (f.level + 2 > sphere_.level()) return false;
    for (std::uint32_t e = 0; e < 3; ++e)
      for (std::uint32_t c : {e, (e + 1) % 3})
        if (sample_[sphere_.midpoints(f.level + 1, 4 * f.face + c)[e]]) return true;
    return false;
  }

 private:
  const GeodesicSphere& sphere_;
  const std::vector<bool>& sample_;
};

// The probe receivers of a light direction L (object space): two squares facing the light behind
// the caster, 1.5 and 2.5 r_b from its centre, of half-widths 1.5 and 2.5 r_b (a 45 degree cone
// from the centre: the light the caster bends by up to 45 degrees), 48 x 48 pixels each.
std::vector<ReceiverPlane> probesFor(const glm::vec3& L, const glm::vec3& O, float r_b) {
  const glm::vec3 up_hint = std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  std::vector<ReceiverPlane> planes;
  for (float d : {1.5f, 2.5f}) {
    ReceiverPlane p;
    if (ReceiverPlane::make(O - d * r_b * L, L, up_hint, d * r_b, 48, p)) planes.push_back(p);
  }
  return planes;
}

// The frame's caustic on a probe: the exact pixel means of an asset of beams (wavefronts), lookups at the pixel
// centres for volumes.
std::vector<glm::vec3> probeImage(const CausticAsset& asset, const CausticFrame& frame, const ReceiverPlane& plane) {
  std::vector<glm::vec3> image(std::size_t(plane.res) * std::size_t(plane.res), glm::vec3(0.0f));
  if (!frame.valid) return image;
  if (asset.hasBeams()) {
    std::vector<WaveBeam> beams;
    for (int k = 0; k < frame.count; ++k)
      if (!asset.frameBeams(frame, k, beams)) throw Error("out of memory decoding a wavefront sample");
    splatWaveBeams(beams.data(), beams.size(), plane, image.data());
    return image;
  }
  for (int j = 0; j < plane.res; ++j)
    for (int i = 0; i < plane.res; ++i) image[std::size_t(j) * std::size_t(plane.res) + std::size_t(i)] = asset.lookup(frame, plane.pixelCentre(i, j), plane.normal);
  return image;
}

// Rel. L1 of the blend against the traced caustic, over every probe and channel.
double probeError(const CausticAsset& asset, const CausticFrame& traced, const CausticFrame& blend, const glm::vec3& L,
                  const glm::vec3& O, float r_b) {
  double diff = 0.0, ref = 0.0;
  for (const ReceiverPlane& plane : probesFor(L, O, r_b)) {
    const std::vector<glm::vec3> a = probeImage(asset, traced, plane), b = probeImage(asset, blend, plane);
    for (std::size_t p = 0; p < a.size(); ++p)
      for (int c = 0; c < 3; ++c) diff += std::fabs(double(b[p][c]) - double(a[p][c])), ref += std::fabs(double(a[p][c]));
  }
  return ref > 0.0 ? diff / ref : (diff > 0.0 ? INFINITY : 0.0);
}

}  // namespace

BakeSummary Baker::bakeAdaptive(const std::string& path, BakeObserver* observer) {
  const auto start = std::chrono::steady_clock::now();
  const std::uint32_t L = plan_.header.geodesic_level;
  const GeodesicSphere sphere(L);
  const std::size_t N = sphere.vertices().size();
  if (plan_.lights.size() != N) throw Error("adaptive light samples need the whole sphere of samples");  // Baker guarantees it
  const AdaptiveDesc& want = plan_.scene.bake.adaptive;
  const glm::vec3 O = frameCentre();
  const float r_b = frameRadius();

  BakeSummary summary;
  AdaptiveStats& st = summary.adaptive;
  st.on = true;
  st.samples.assign(L + 1, 0), st.tested.assign(L + 1, 0), st.split.assign(L + 1, 0), st.balance.assign(L + 1, 0);
  st.median_error.assign(L + 1, 0.0);
  summary.photons_per_sample = plan_.photons;

  // 1. Every vertex of level 1 is a sample.
  std::vector<bool> sample(N, false);
  for (std::uint64_t v = 0; v < format::geodesicVertexCount(1); ++v) sample[v] = true;
  const ImpliedHierarchy hierarchy(sphere, sample);

  // The traced payloads live in a scratch asset of the round (all samples and candidates), built in
  // memory and read by the runtime to compare blends; the next round's scratch copies them from it.
  std::unique_ptr<CausticAsset> scratch;
  std::vector<std::uint8_t> scratch_bytes;  // what `scratch` borrows
  std::vector<std::int64_t> at(N, -1);      // vertex -> its sample index in `scratch`
  const std::uint64_t grid = samples_->workPerSample();
  std::vector<std::uint8_t> payload;
  // Writes an asset of `vertices` (ascending) to `out` (empty: into memory, returned in `bytes`),
  // tracing those not in the scratch asset.
  auto writeAsset = [&](const std::vector<std::uint32_t>& vertices, const std::string& out, std::vector<std::uint8_t>* bytes) {
    std::vector<format::LightSample> lights;
    for (std::uint32_t v : vertices) lights.push_back(plan_.lights[v]);
    format::AssetWriter writer;
    if (format::Status s = out.empty() ? writer.openInMemory(metadata(lights)) : writer.open(out, metadata(lights)); !s.ok())
      throw Error(s.message, Error::Kind::Io);
    for (std::uint32_t i = 0; i < vertices.size(); ++i) {
      const std::uint32_t v = vertices[i];
      format::Status s;
      if (scratch && at[v] >= 0) {
        const std::size_t k = std::size_t(at[v]);
        s = writer.writeEncodedSample(i, assetView(*scratch).payloadBytes(k), assetView(*scratch).payloadSize(k));
      } else {
        bakeSamplePayload(v, payload, summary, nullptr);
        ++st.traced;
        if (observer != nullptr && !observer->progress(std::uint64_t(st.traced) * grid, std::uint64_t(N) * grid, st.traced - 1, std::uint32_t(N)))
          throw Error("bake cancelled", Error::Kind::Cancelled);
        s = writer.writeEncodedSample(i, payload.data(), payload.size());
      }
      if (!s.ok()) throw Error(s.message, Error::Kind::Io);
    }
    if (format::Status s = writer.finish(); !s.ok()) throw Error(s.message, Error::Kind::Io);
    if (bytes != nullptr) *bytes = writer.takeBytes();
    return writer.bytesWritten();
  };
  auto sampleVertices = [&](const std::vector<std::uint32_t>& extra) {
    std::vector<std::uint32_t> v(extra);
    for (std::uint32_t i = 0; i < N; ++i)
      if (sample[i]) v.push_back(i);
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  tbb::task_arena arena(plan_.threads);
  std::vector<double> error(N, -1.0);           // a tested midpoint's error (< 0: untested)
  std::vector<std::vector<double>> level_errors(L + 1);
  std::vector<std::uint32_t> tested;           // every midpoint traced so far, kept or not
  for (;;) {
    // 2. New candidates: the untested edge midpoints of the leaves (finer than L cannot split).
    struct Candidate {
      std::uint32_t m, a, b;  // the midpoint of edge (a, b)
    };
    std::vector<Candidate> candidates;
    std::vector<FaceRef> leaves;
    for (const FaceRef& f : hierarchy.leaves()) {
      if (f.level >= L) continue;
      leaves.push_back(f);
      const Face& v = sphere.faces(f.level)[f.face];
      const Face& m = sphere.midpoints(f.level, f.face);
      for (std::uint32_t e = 0; e < 3; ++e)
        if (!sample[m[e]] && error[m[e]] < 0.0) {
          error[m[e]] = 0.0;  // listed once
          candidates.push_back({m[e], v[e], v[(e + 1) % 3]});
        }
    }

    // 3. Trace them into a new scratch asset, with every sample and midpoint so far.
    if (!candidates.empty()) {
      for (const Candidate& c : candidates) tested.push_back(c.m);
      const std::vector<std::uint32_t> vertices = sampleVertices(tested);
      std::vector<std::uint8_t> next_bytes;
      (void)writeAsset(vertices, std::string(), &next_bytes);  // copies the kept payloads from `scratch`
      auto next = std::make_unique<CausticAsset>();
      if (Status s = next->openBorrowed(next_bytes.data(), next_bytes.size()); !s.ok())
        throw Error("adaptive bake: " + s.message, Error::Kind::Io);
      scratch = std::move(next);
      scratch_bytes.swap(next_bytes);  // the old bytes go once nothing borrows them
      std::fill(at.begin(), at.end(), -1);
      for (std::size_t i = 0; i < vertices.size(); ++i) at[vertices[i]] = std::int64_t(i);

      // 4. Each midpoint's caustic against the blend of its edge's two samples there.
      arena.execute([&] {
        tbb::parallel_for(std::size_t(0), candidates.size(), [&](std::size_t i) {
          const Candidate& c = candidates[i];
          const auto& d = plan_.lights[c.m].direction;
          const glm::vec3 Lm(d[0], d[1], d[2]);
          const std::uint32_t one = std::uint32_t(at[c.m]), two[2] = {std::uint32_t(at[c.a]), std::uint32_t(at[c.b])};
          const float w1 = 1.0f, w2[2] = {0.5f, 0.5f};
          const CausticFrame traced = scratch->prepareSamples(Lm, glm::mat4(1.0f), &one, &w1, 1);
          const CausticFrame blend = scratch->prepareSamples(Lm, glm::mat4(1.0f), two, w2, 2);
          error[c.m] = probeError(*scratch, traced, blend, Lm, O, r_b);
        });
      });
      for (const Candidate& c : candidates) {
        const std::uint32_t level = format::geodesicLevelOf(c.m);
        ++st.tested[level], level_errors[level].push_back(error[c.m]);
      }
    }

    // 5. The leaves whose worst midpoint is off by more than the tolerance: of the coarsest level
    //    that has any, worst first while the budget lasts. Coarse to fine: spending the budget
    //    at any level in the order of the probes' error (tried: the worst half a round) left
    //    more level-2 faces and was worse on the bunny's floor, 38.0 % against 35.2 % mean rel.
    //    L1 over 8 random lights at 625 and 603 samples (README "Wavefront light samples").
    std::vector<std::pair<double, FaceRef>> wanted;
    for (const FaceRef& f : leaves) {
      double worst = 0.0;
      for (std::uint32_t m : sphere.midpoints(f.level, f.face))
        if (!sample[m]) worst = std::max(worst, error[m]);
      if (worst > double(want.tolerance)) wanted.push_back({worst, f});
    }
    if (wanted.empty()) break;
    std::uint32_t coarsest = L;
    for (const auto& w : wanted) coarsest = std::min(coarsest, w.second.level);
    wanted.erase(std::remove_if(wanted.begin(), wanted.end(), [&](const auto& w) { return w.second.level != coarsest; }),
                 wanted.end());
    std::stable_sort(wanted.begin(), wanted.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    double bytes = 0.0;
    for (std::uint32_t v = 0; v < N; ++v)
      if (sample[v] && at[v] >= 0) bytes += double(assetView(*scratch).payloadSize(std::size_t(at[v])));
    for (const auto& [worst, f] : wanted) {
      double more = 0.0;
      for (std::uint32_t m : sphere.midpoints(f.level, f.face))
        if (!sample[m] && at[m] >= 0) more += double(assetView(*scratch).payloadSize(std::size_t(at[m])));
      if (want.budget_mb > 0.0 && bytes + more > want.budget_mb * 1e6) {
        st.budget_reached = true;
        break;
      }
      bytes += more;
      for (std::uint32_t m : sphere.midpoints(f.level, f.face)) sample[m] = true;
      ++st.split[f.level + 1];
    }

    // 6. Neighbours within one level: split every leaf with a finer vertex on an edge, until none.
    //    (Balance may pass the budget by a few samples: continuity comes first.)
    for (bool changed = true; changed;) {
      changed = false;
      for (const FaceRef& f : hierarchy.leaves())
        if (hierarchy.unbalanced(f)) {
          for (std::uint32_t m : sphere.midpoints(f.level, f.face)) sample[m] = true;
          ++st.balance[f.level + 1];
          changed = true;
        }
    }
    // Past the budget, finer candidates would be traced only to be dropped.
    if (st.budget_reached) break;
  }
  for (std::uint32_t k = 0; k <= L; ++k)
    if (!level_errors[k].empty()) {
      std::vector<double>& e = level_errors[k];
      std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(e.size() / 2), e.end());
      st.median_error[k] = e[e.size() / 2];
    }

  // 7. The asset: the samples kept (any that balance added last are traced now).
  const std::vector<std::uint32_t> vertices = sampleVertices({});
  for (std::uint32_t v : vertices) ++st.samples[format::geodesicLevelOf(v)];
  summary.bytes = writeAsset(vertices, path, nullptr);
  summary.samples = std::uint32_t(vertices.size());
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace caustica
