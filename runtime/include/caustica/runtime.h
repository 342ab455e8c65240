#pragma once
// The Caustica runtime: what a game links to light its receivers with a baked caustic, by the
// rotation-aligned lookup of [003] (C. Wyman, C. Hansen, P. Shirley, "Interactive Caustics Using
// Local Precomputed Irradiance", Pacific Graphics 2004, §5).
//
//   caustica::CausticAsset asset;
//   if (!asset.openFile("glass.caustic").ok()) ...            // memory-mapped; or openMemory (a copy),
//                                                                // openBorrowed (zero-copy over your bytes)
//   caustica::LookupOptions opt;                                 // rotated + direction by default
//   caustica::CausticFrame frame = asset.prepare(light_dir_world, object_to_world, opt);  // per frame
//   glm::vec3 rgb = asset.lookup(frame, p_world, n_world);       // per receiver point, any thread
//
// The result is E_spec / E0 per channel: multiply by the light's irradiance E0 (and the
// receiver's albedo / pi for outgoing radiance). Points outside the baked volume get zero.
// No exception crosses this API, nothing aborts, and lookup() neither allocates nor locks.
// Depends on the standard library, GLM and formats/ only.
//
// Safety. A frame is bound to the asset that prepared it: lookup() with another asset's frame
// returns zero. prepare() refuses a pose with non-uniform scale or shear (an invalid frame).
// Payload checksums are verified up front when the asset is opened, or once per light sample on
// its first use in prepare() (OpenOptions): a corrupted sample makes the frame invalid
// (CausticFrame::corrupted) instead of lighting the scene with garbage.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "caustica/format/asset.h"
#include "caustica/geodesic_sphere.h"
#include "caustica/medium.h"
#include "caustica/wavefront_lookup.h"

namespace caustica {

namespace format {
class AssetView;  // caustica/internal/asset_view.h: the tools' view of the whole asset
}  // namespace format

using format::Status;

// How the three light samples around the light direction are combined ([003] §5.2).
enum class LookupMethod : std::uint32_t {
  Nearest = 0,  // the closest light sample alone (step 1 of §5.1): pops as the light moves
  Blend = 1,    // the three samples, barycentric weights, no rotation: ghosting (Figure 7)
  Rotated = 2,  // rotation-aligned barycentric blend, steps A-G: the default
};

// How the stored irradiance (on a surface facing the object's centre) is carried to the
// receiver's real normal (docs/DESIGN.md "Conventions").
enum class NormalMode : std::uint32_t {
  Cosine = 0,     // [003]: g * max(0, n . n_fixed)
  Direction = 1,  // stored mean direction w: g * max(0, -w . n) / max(delta, -w . n_fixed)
};

// When payload checksums are verified (the metadata's always are, when the asset is opened).
enum class PayloadVerification : std::uint32_t {
  UpFront = 0,     // on open: every payload read once (the whole file)
  OnFirstUse = 1,  // in prepare(), once per light sample the first time it is picked: opening a
                   // memory-mapped asset then reads only the samples that are looked up
};

struct OpenOptions {
  PayloadVerification verify = PayloadVerification::UpFront;
};

// How the exact beams of a wavefront frame (frameBlendedBeams) combine its samples.
enum class WaveBlend : std::uint32_t {
  CrossFade = 0,  // each sample's own beams, weighted: what lookup() does
  PerRay = 1,     // per ray where the samples agree on the path, a cross-fade elsewhere (wavefront_blend.h)
};

struct LookupOptions {
  LookupMethod method = LookupMethod::Rotated;
  NormalMode normal = NormalMode::Direction;
  float delta = 0.05f;  // lower bound of -w . n_fixed in the Direction mode
  WaveBlend wave_blend = WaveBlend::CrossFade;  // wavefront frames' exact beams only
};

// Everything a lookup needs for one light direction and pose, computed once per frame by
// prepare(). Plain data: copy it freely, share it between threads.
struct CausticFrame {
  static constexpr int kMaxSamples = 3;
  int count = 0;                      // samples used (0: no light sample, lookups return zero)
  std::uint32_t sample[kMaxSamples];  // payload indices
  float weight[kMaxSamples];          // barycentric weights, summing to 1
  glm::mat3 point[kMaxSamples];       // volume coordinates from world: v = point * p + offset
  glm::vec3 offset[kMaxSamples];      //   (grid: in cells; shells: relative to O, object units)
  glm::mat3 normal[kMaxSamples];      // sample-frame normal from world normal
  float angle[kMaxSamples][2];        // wavefront samples: the light's angle from the sample's along
                                      //   its disk frame's axes (wavefront_lookup.h), 0 unless Rotated
  LookupOptions options;
  std::uint64_t asset = 0;  // the asset that prepared it (CausticAsset::id()); lookups by another return zero
  bool valid = false;
  bool clamped = false;    // the light was outside the asset's light domain and moved to its edge
  bool corrupted = false;  // a light sample it needs failed its checksum (invalid frame)
  bool non_uniform = false;  // the pose has non-uniform scale or shear (invalid frame)
  float falloff = 1.0f;      // preparePoint: 1 / |S - O|^2 (world units) times the spot's profile at O;
                             //   1 for a directional light. Every lookup is multiplied by it.
  glm::vec3 centre_world{0.0f};  // O, the caster's bounding centre, in world space
  float world_per_object = 1.0f; // the pose's uniform scale
  glm::vec3 light_object{0.0f};  // the light direction in object space (unit; after any clamp to the
                                 //   domain): where a spherical-harmonic asset evaluates its fit
};

// One light sample's share of the fluence channel at a point (CausticAsset::fluenceAt): F/E0
// times the sample's weight (and the frame's falloff), and the unit mean propagation direction of
// that light in world space (zero where there is none).
struct FluenceSample {
  glm::vec3 rgb{0.0f};
  glm::vec3 dir{0.0f};
};

// How inscatter() marches a view ray (docs/DESIGN.md "Volume caustics").
struct InscatterOptions {
  float step = 0.5f;           // the step, in volume cells (grid, vdb: finest voxels; shells: local shell spacing)
  int max_steps = 1 << 16;     // per ray: past this the step grows so that the ray still ends
};

// A spot light's cone (preparePoint): full intensity within acos(cos_inner) of `axis` (unit,
// world, the direction the spot points), none beyond acos(cos_outer), smoothstep between.
struct SpotCone {
  glm::vec3 axis{0.0f, -1.0f, 0.0f};
  float cos_inner = 0.9f, cos_outer = 0.8f;
};

class CausticAsset {
 public:
  CausticAsset();
  ~CausticAsset();
  CausticAsset(CausticAsset&&) noexcept;
  CausticAsset& operator=(CausticAsset&&) noexcept;

  // The file memory-mapped (read in where the OS cannot map it): the pages a lookup touches are
  // read, and shared with the page cache.
  [[nodiscard]] Status openFile(const std::string& path, const OpenOptions& options = {}) noexcept;
  // A copy of the caller's bytes.
  [[nodiscard]] Status openMemory(const void* data, std::size_t size, const OpenOptions& options = {}) noexcept;
  // Zero-copy over bytes the caller owns (4-byte aligned; 16 for float sparse payloads in place):
  // they must stay alive and unchanged until close() or destruction.
  [[nodiscard]] Status openBorrowed(const void* data, std::size_t size, const OpenOptions& options = {}) noexcept;
  void close() noexcept;
  [[nodiscard]] bool isOpen() const noexcept;
  // The asset's header (its caster's frame, material, volume) and its number of light samples;
  // a default header and 0 when nothing is open. The whole validated asset (light samples,
  // payloads, radii, mesh report) is the tools' business: caustica/internal/asset_view.h.
  [[nodiscard]] const format::AssetHeader& header() const noexcept;
  [[nodiscard]] std::size_t sampleCount() const noexcept;
  // A process-unique id of the open asset (0 when none): what frames are bound to.
  [[nodiscard]] std::uint64_t id() const noexcept;
  // Light sample s's checksum (computed now unless already known).
  [[nodiscard]] Status verifySample(std::uint32_t s) const noexcept;

  // Per frame: `light_dir_world` points towards the light; `object_to_world` is affine with a
  // uniform scale (rotation, translation, one scale factor, a mirror allowed; columns equal in
  // length within 0.1 % and orthogonal within 1e-3, else the frame is invalid). Picks the light
  // samples and their rotations ([003] step 1 and B-D).
  [[nodiscard]] CausticFrame prepare(const glm::vec3& light_dir_world, const glm::mat4& object_to_world,
                                     const LookupOptions& options = {}) const noexcept;
  // A point light at `light_position_world` (a spot light with `spot`): the caster is lit as by a
  // directional light from its bounding centre O's direction, L = (S - O) / |S - O|, dimmed by
  // the inverse square of that distance (and the spot's profile towards O): lookups then give E/I,
  // I the light's intensity (W/sr). The rays a near light sends diverge across the caster by up
  // to asin(r_b / |S - O|) and the falloff varies over it by about 2 r_b / |S - O|, so the caustic
  // is off by O(r_b / d): README "Point and spot lights" measures it against a true point light.
  // An invalid frame when S is inside the bounding sphere (no direction is right there).
  [[nodiscard]] CausticFrame preparePoint(const glm::vec3& light_position_world, const glm::mat4& object_to_world,
                                          const LookupOptions& options = {}, const SpotCone* spot = nullptr) const noexcept;
  // The same with the samples given: the blend of samples[0..count) (indices into the asset's light samples,
  // count <= 3) with the given weights (normalised here), each rotated onto the light as
  // options.method says. What prepare() does once it has picked; for measuring a blend (the
  // adaptive bake's test of an edge midpoint) or an engine's own choice of samples. An invalid
  // frame for a bad index, a non-positive weight sum, or a symmetric asset.
  [[nodiscard]] CausticFrame prepareSamples(const glm::vec3& light_dir_world, const glm::mat4& object_to_world,
                                            const std::uint32_t* samples, const float* weights, int count,
                                            const LookupOptions& options = {}) const noexcept;

  // E_spec/E0 at world point p on a receiver with unit world normal n (steps E-G).
  [[nodiscard]] glm::vec3 lookup(const CausticFrame& frame, const glm::vec3& p, const glm::vec3& n) const noexcept;
  // lookup() for count points; on a dense grid, eight at a time with SIMD where the CPU has it
  // (lookupBatchIsSimd), with results equal to lookup()'s to the bit.
  void lookupBatch(const CausticFrame& frame, const glm::vec3* p, const glm::vec3* n, glm::vec3* rgb,
                   std::size_t count) const noexcept;
  // Whether lookupBatch takes grid assets eight points at a time on this CPU (x86-64 with AVX2).
  [[nodiscard]] static bool lookupBatchIsSimd() noexcept;

  // Whether the asset's light samples are beams (a wavefront asset) whose exact splat frameBeams()
  // and frameBlendedBeams() give, and whose in-scattering beam_inscatter.h integrates; false for
  // a volume of cells (and when nothing is open).
  [[nodiscard]] bool hasBeams() const noexcept;

  // Wavefront assets: every beam of the frame's k-th sample (all sheets, ghost beams included) as
  // lookup() sees it, rays moved by its derivatives, rotated and posed, in world space, flux in
  // world units and times the sample's weight: splat them (splatBeamFlux, wavefront_splat.h) for
  // the exact mean of lookup() over each pixel of a plane. False for a volume asset, an invalid
  // frame, k out of range, or no memory.
  [[nodiscard]] bool frameBeams(const CausticFrame& frame, int k, std::vector<WaveBeam>& out) const noexcept;
  // Every beam of the whole frame, its samples combined as frame.options.wave_blend says: with
  // CrossFade the union of frameBeams() over its samples, with PerRay the per-ray blend
  // (wavefront_blend.h). `fell_back` (may be null): the share of the flux in cross-faded beams.
  [[nodiscard]] bool frameBlendedBeams(const CausticFrame& frame, std::vector<WaveBeam>& out, double* fell_back = nullptr) const noexcept;

  // The fluence channel (format/asset.h kChannelFluence) at world point p, per light sample of the
  // frame: what a medium scatters. Returns the samples written (frame.count), 0 for an asset
  // without the channel (or a wavefront asset, whose beams beam_inscatter.h integrates).
  [[nodiscard]] int fluenceAt(const CausticFrame& frame, const glm::vec3& p,
                              FluenceSample out[CausticFrame::kMaxSamples]) const noexcept;
  // The in-scattered radiance of the caustic along the world ray origin + t dir, t in [0, t_max]
  // (dir need not be unit; t_max may be +inf), per unit E0, through `medium` (coefficients per
  // world unit): paper 002 eq. 4, R = int exp(-c_e (l1 + l2)) c_s f_p(w . -dir) F dt, with F the
  // fluence channel, w its mean direction per sample, l2 the ray's path in the medium from the
  // origin, and l1 the light's path in the medium since it left the caster: baked into the
  // fluence, exactly per photon, when the bake's scene had a medium (AssetHeader::light_extinction;
  // `medium` then sets the scattering, the phase function and the view's attenuation), else
  // estimated back along -w to the caster's bounding sphere (exact for light that left it in a
  // straight line). Midpoint rule on steps of options.step cells, the ray clipped to the medium
  // and the volume. Zero without the channel.
  [[nodiscard]] glm::vec3 inscatter(const CausticFrame& frame, const glm::vec3& origin, const glm::vec3& dir, float t_max,
                                    const Medium& medium, const InscatterOptions& options = {}) const noexcept;
  // The world length of one volume cell near p (grid, vdb: the finest voxel; shells: the local
  // shell spacing): inscatter()'s step unit. 0 for a wavefront asset (no cells) and for a frame
  // that is invalid or of another asset.
  [[nodiscard]] float fluenceStep(const CausticFrame& frame, const glm::vec3& p) const noexcept;
  // The distance from O beyond which the volume holds nothing (object units).
  [[nodiscard]] float volumeReach() const noexcept;
  // The asset's reach (its header's volume radius) in the frame's world units, about
  // frame.centre_world: beyond it lookups, light maps and gathered beams are zero.
  [[nodiscard]] float frameReach(const CausticFrame& frame) const noexcept;

  // One light sample's value in its own frame (object space), with the receiver normal n: the
  // building block of lookup(), exposed for tests and tools.
  [[nodiscard]] glm::vec3 sampleValue(std::uint32_t sample, const glm::vec3& p_object, const glm::vec3& n_object,
                                      const LookupOptions& options) const noexcept;

 private:
  friend struct CausticAssetAccess;  // the runtime's own internals (runtime/src/caustic_asset_access.h)
  [[nodiscard]] const format::AssetView& view() const noexcept;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace caustica
