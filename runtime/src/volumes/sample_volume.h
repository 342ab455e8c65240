#pragma once
// One representation of a light sample's stored light (docs/DESIGN.md "Layout"): what differs
// between a dense grid, a sparse brick volume, geodesic shells and a wavefront is behind this
// interface, one file each (grid_volume.cpp, sparse_volume.cpp, shell_volume.cpp,
// wavefront_volume.cpp). CausticAsset holds the one made for its asset when it opens
// (makeSampleVolume, volume_registry.cpp: the one place that names the volume types), and the
// C API asks it for what is the kind's own (the GPU lattice, shell tables, grid textures).
// Internal to the runtime: not installed.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "caustica/format/asset_reader.h"
#include "caustica/runtime.h"

namespace caustica {

// What a shader's lookup needs of the volume besides the frame's samples (caustica_gpu_frame's
// `lattice` entries 1 to 3): see each kind.
struct GpuLattice {
  float resolution = 0.0f;  // cells per axis, shells, or rays per side
  float spacing = 0.0f;     // a cell's edge (grid, vdb), the ray spacing (wavefront), 0 (shells)
  float reach = 0.0f;       // the volume's radius (grid, vdb: half-width), outermost shell, or reach
};

class SampleVolume {
 public:
  virtual ~SampleVolume() = default;

  // prepare() composes each sample's map from world space to rel = p' - O in the sample's frame
  // (object units) as v = M p + b; the volume turns it into its own coordinates (a lattice: cells
  // with centres on integers). Identity by default.
  virtual void volumeFromRelative(glm::mat3& M, glm::vec3& b) const noexcept { (void)M, (void)b; }
  // Whether prepare() gives each sample the angle from its light to the current one (the
  // wavefront's derivative moves).
  [[nodiscard]] virtual bool followsTheLight() const noexcept { return false; }

  // The weighted sum of the frame's samples at world point p with world normal n ([003] steps
  // E-G), before the frame's falloff.
  [[nodiscard]] virtual glm::vec3 blend(const CausticFrame& frame, const glm::vec3& p, const glm::vec3& n) const noexcept = 0;
  // Whether blendBatch() has a path of its own (the grid's, eight points at a time).
  [[nodiscard]] virtual bool hasBatchPath() const noexcept { return false; }
  // lookupBatch's fast path: does the first points it can, returns how many (the caller looks up
  // the rest one by one), results equal to blend() times the falloff to the bit. None by default.
  [[nodiscard]] virtual std::size_t blendBatch(const CausticFrame& frame, const glm::vec3* p, const glm::vec3* n, glm::vec3* rgb,
                                               std::size_t count) const noexcept {
    (void)frame, (void)p, (void)n, (void)rgb, (void)count;
    return 0;
  }
  // Sample s alone at an object-space point (CausticAsset::sampleValue).
  [[nodiscard]] virtual glm::vec3 sampleValue(std::uint32_t s, const glm::vec3& p_object, const glm::vec3& n_object,
                                              const LookupOptions& options) const noexcept = 0;

  // The fluence channel of sample s at its volume coordinates v, and the luminance-weighted
  // direction of that light in the sample's frame; zero outside the volume and without cells.
  [[nodiscard]] virtual glm::vec3 fluence(std::uint32_t s, const glm::vec3& v, glm::vec3& dir) const noexcept {
    (void)s, (void)v;
    dir = glm::vec3(0.0f);
    return dir;
  }
  // The length of a cell at distance r from O (object units): inscatter()'s step unit; 0 where
  // there are no cells.
  [[nodiscard]] virtual float cellLength(float r) const noexcept {
    (void)r;
    return 0.0f;
  }
  // Beyond this distance from O the volume holds nothing (object units).
  [[nodiscard]] virtual float reach() const noexcept = 0;

  // Whether the samples are beams (CausticAsset::hasBeams).
  [[nodiscard]] virtual bool hasBeams() const noexcept { return false; }
  // The beams of the frame's k-th sample, posed (CausticAsset::frameBeams), and of the whole frame
  // (frameBlendedBeams); false for a kind without beams. May throw std::bad_alloc.
  [[nodiscard]] virtual bool beams(const CausticFrame& frame, int k, std::vector<WaveBeam>& out) const {
    (void)frame, (void)k, (void)out;
    return false;
  }
  [[nodiscard]] virtual bool blendedBeams(const CausticFrame& frame, std::vector<WaveBeam>& out, double* fell_back) const {
    (void)frame, (void)out, (void)fell_back;
    return false;
  }

  // Whether a sample needs more than its checks on first use (a compact wavefront: its decode),
  // and that step for sample s once its checksum has passed: false leaves the sample unusable.
  // Thread-safe and lock-free; after it returned true, the sample's data stay until the volume goes.
  [[nodiscard]] virtual bool preparesSamples() const noexcept { return false; }
  [[nodiscard]] virtual bool prepareSample(std::uint32_t s) const noexcept {
    (void)s;
    return true;
  }
  // Wavefront kinds: sample s's payload as the lookups read it (decoded for a compact asset), and
  // its bytes as a shader reads them; null / false for other kinds, and before prepareSample(s).
  [[nodiscard]] virtual const format::WavefrontPayload* wavefront(std::uint32_t s) const noexcept {
    (void)s;
    return nullptr;
  }
  [[nodiscard]] virtual bool decodedPayload(std::uint32_t s, const std::uint8_t*& data, std::uint64_t& size) const noexcept {
    (void)s, (void)data, (void)size;
    return false;
  }

  // The GPU lookup's view of the volume (caustica_frame_gpu).
  [[nodiscard]] virtual GpuLattice gpuLattice() const noexcept = 0;
  // The tables a shader walks to find a direction's shell cells (caustica_shell_tables: u32
  // words, layout in caustica_runtime.h); false for a kind without shells. May throw bad_alloc.
  [[nodiscard]] virtual bool shellTables(std::vector<std::uint32_t>& words) const {
    (void)words;
    return false;
  }
  // Whether the volume is a dense grid a GPU samples as 3D textures (caustica_grid_texture_*).
  [[nodiscard]] virtual bool denseTextures() const noexcept { return false; }

  // The stored field as voxels (caustica export, the lookup benchmark's dense baseline): whether
  // the kind stores a field at all (beams do not: their value depends on the receiver), the voxels
  // per axis of its cube (0: it has no cube lattice; the caller chooses), and sample s's value and
  // luminance-weighted direction (unit, or +z where there is none) at voxel (i, j, k) of that
  // many per axis over the volume's cube, whose centre is p_object.
  [[nodiscard]] virtual bool storesField() const noexcept { return true; }
  [[nodiscard]] virtual int fieldResolution() const noexcept { return 0; }
  virtual void fieldVoxel(std::uint32_t s, int i, int j, int k, const glm::vec3& p_object, glm::vec3& rgb, glm::vec3& dir) const noexcept {
    (void)s, (void)i, (void)j, (void)k, (void)p_object;
    rgb = glm::vec3(0.0f), dir = glm::vec3(0.0f, 0.0f, 1.0f);
  }
};

// The volume of an open asset's type; null for a type this runtime cannot look up.
[[nodiscard]] std::unique_ptr<SampleVolume> makeSampleVolume(const format::AssetView& view);

// The representations (one file each); makeSampleVolume picks.
[[nodiscard]] std::unique_ptr<SampleVolume> makeGridVolume(const format::AssetView& view);
[[nodiscard]] std::unique_ptr<SampleVolume> makeSparseVolume(const format::AssetView& view);
[[nodiscard]] std::unique_ptr<SampleVolume> makeShellVolume(const format::AssetView& view);
[[nodiscard]] std::unique_ptr<SampleVolume> makeWavefrontVolume(const format::AssetView& view);
[[nodiscard]] std::unique_ptr<SampleVolume> makeHarmonicVolume(const format::AssetView& view);  // grid or shells, encoding sh_half

// The blend loop shared by the cell volumes: Kind::value(s, v, n_s, options, angle) reads one
// sample at its volume coordinates v with the normal n_s in its frame; Kind::prefetch(frame, v)
// may start the samples' memory reads first.
template <class Kind>
class BlendOfSamples : public SampleVolume {
 public:
  [[nodiscard]] glm::vec3 blend(const CausticFrame& frame, const glm::vec3& p, const glm::vec3& n) const noexcept final {
    const Kind& kind = static_cast<const Kind&>(*this);
    glm::vec3 v[CausticFrame::kMaxSamples];
    for (int k = 0; k < frame.count; ++k) v[k] = frame.point[k] * p + frame.offset[k];
    kind.prefetch(frame, v);
    glm::vec3 sum(0.0f);
    for (int k = 0; k < frame.count; ++k)
      sum += frame.weight[k] * kind.value(frame.sample[k], v[k], frame.normal[k] * n, frame.options, frame.angle[k]);
    return sum;
  }
  void prefetch(const CausticFrame& frame, const glm::vec3* v) const noexcept { (void)frame, (void)v; }
};

// The receiver-normal factor of a cell volume (docs/DESIGN.md "Conventions"): `rel` = p' - O in
// the sample's frame, `n` the receiver normal there, `dir` the interpolated luminance-weighted
// mean propagation direction (unnormalised, may be zero).
[[nodiscard]] inline float normalFactor(const glm::vec3& rel, const glm::vec3& n, const glm::vec3& dir, const LookupOptions& o) noexcept {
  const float r = glm::length(rel);
  if (!(r > 0.0f)) return 0.0f;
  const glm::vec3 n_fixed = -rel / r;
  if (o.normal == NormalMode::Cosine) return std::max(0.0f, glm::dot(n, n_fixed));
  const float dl = glm::length(dir);
  if (!(dl > 0.0f)) return 0.0f;
  const glm::vec3 w = dir / dl;
  return std::max(0.0f, -glm::dot(w, n)) / std::max(o.delta, -glm::dot(w, n_fixed));
}
// The luminance of a cell's rgb (the weight of its direction in the interpolated mean).
[[nodiscard]] inline float luminance(const float rgb[3]) noexcept { return (rgb[0] + rgb[1] + rgb[2]) * (1.0f / 3.0f); }

}  // namespace caustica
