// The runtime lookup ([003]: C. Wyman, C. Hansen, P. Shirley, "Interactive Caustics Using Local
// Precomputed Irradiance", Pacific Graphics 2004, §5): opening an asset, the per-frame choice of
// samples and their rotations (light_sample_choice.h), and the per-point fetch, which is the
// representation's (volumes/sample_volume.h).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <new>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/gtc/matrix_access.hpp>

#include "caustica/light_domain.h"
#include "caustica/rotation.h"
#include "caustica/internal/asset_view.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_rays.h"
#include "grid_lookup_simd.h"
#include "caustic_asset_access.h"
#include "light_sample_choice.h"
#include "volumes/sample_volume.h"

namespace caustica {

// Process-unique asset ids (frames carry their asset's).
std::atomic<std::uint64_t> g_next_asset_id{1};

// The state of a light sample's checksum.
enum SampleCheck : std::uint8_t { kUnchecked = 0, kGood = 1, kBad = 2 };

struct CausticAsset::Impl {
  format::AssetFile file;                  // owned bytes: a memory map or a copy
  format::AssetView borrowed;              // openBorrowed(): a view over the caller's bytes
  const format::AssetView* asset = nullptr;  // whichever of the two is open
  std::uint64_t id = 0;
  std::unique_ptr<std::atomic<std::uint8_t>[]> checked;  // per sample: SampleCheck
  glm::vec3 centre{0.0f};
  std::unique_ptr<LightSampleChoice> choice;  // which samples a light blends
  std::unique_ptr<SampleVolume> volume;       // the representation (volumes/sample_volume.h)

  // Lock-free once per sample: two threads may both compute a checksum; both store the same. A
  // volume that prepares its samples (a compact wavefront decodes) does so here, after the
  // checksum: its decode checks the rest of the payload.
  bool sampleGood(std::uint32_t s) const {
    std::uint8_t state = checked[s].load(std::memory_order_acquire);
    if (state == kUnchecked) {
      try {
        const bool good = volume->preparesSamples() ? asset->verifyChecksum(s).ok() && volume->prepareSample(s) : asset->verifySample(s).ok();
        state = good ? kGood : kBad;
      } catch (...) {  // out of memory for the message: undecided, try again next time
        return false;
      }
      checked[s].store(state, std::memory_order_release);
    }
    return state == kGood;
  }

  Status init(const format::AssetView& view, const OpenOptions& options) {
    asset = &view;
    id = g_next_asset_id.fetch_add(1);
    checked = std::make_unique<std::atomic<std::uint8_t>[]>(view.sampleCount());
    const format::AssetHeader& h = view.header();
    centre = glm::vec3(h.centre[0], h.centre[1], h.centre[2]);
    choice = std::make_unique<LightSampleChoice>(view);
    volume = makeSampleVolume(view);
    if (!volume) return Status{format::ErrorCode::UnsupportedVersion, "a volume type this runtime cannot look up"};
    // Samples a volume prepares wait for their first use however they were verified.
    const std::uint8_t initial = options.verify == PayloadVerification::UpFront && !volume->preparesSamples() ? kGood : kUnchecked;
    for (std::size_t i = 0; i < view.sampleCount(); ++i) checked[i].store(initial);
    return Status::success();
  }
};

const SampleVolume* CausticAssetAccess::volume(const CausticAsset& asset) noexcept {
  return asset.impl_ ? asset.impl_->volume.get() : nullptr;
}

bool CausticAssetAccess::sampleGood(const CausticAsset& asset, std::uint32_t s) noexcept {
  return asset.impl_ && s < asset.view().sampleCount() && asset.impl_->sampleGood(s);
}

const format::WavefrontPayload* CausticAssetAccess::wavefront(const CausticAsset& asset, std::uint32_t s) noexcept {
  if (!sampleGood(asset, s)) return nullptr;
  return asset.impl_->volume->wavefront(s);
}

bool CausticAssetAccess::payload(const CausticAsset& asset, std::uint32_t s, const std::uint8_t*& data, std::uint64_t& size) noexcept {
  if (!sampleGood(asset, s)) return false;
  if (!asset.impl_->volume->decodedPayload(s, data, size)) data = asset.view().payloadBytes(s), size = asset.view().payloadSize(s);
  return true;
}

const format::AssetView& assetView(const CausticAsset& asset) noexcept { return CausticAssetAccess::view(asset); }

bool storesField(const CausticAsset& asset) noexcept {
  const SampleVolume* v = CausticAssetAccess::volume(asset);
  return v != nullptr && v->storesField();
}

bool hasBatchPath(const CausticAsset& asset) noexcept {
  const SampleVolume* v = CausticAssetAccess::volume(asset);
  return v != nullptr && v->hasBatchPath();
}

int fieldResolution(const CausticAsset& asset) noexcept {
  const SampleVolume* v = CausticAssetAccess::volume(asset);
  return v != nullptr ? v->fieldResolution() : 0;
}

void fieldVoxel(const CausticAsset& asset, std::uint32_t s, int n, int i, int j, int k, glm::vec3& rgb, glm::vec3& dir) noexcept {
  rgb = glm::vec3(0.0f), dir = glm::vec3(0.0f, 0.0f, 1.0f);
  const SampleVolume* v = CausticAssetAccess::volume(asset);
  if (v == nullptr || n < 1 || !CausticAssetAccess::sampleGood(asset, s)) return;
  // Voxel centres over the volume's cube [O - R, O + R]^3.
  const format::AssetHeader& h = asset.header();
  const glm::vec3 O(h.centre[0], h.centre[1], h.centre[2]);
  const float step = 2.0f * h.volume_radius / float(n);
  const glm::vec3 p = O - glm::vec3(h.volume_radius) + (glm::vec3(float(i), float(j), float(k)) + 0.5f) * step;
  v->fieldVoxel(s, i, j, k, p, rgb, dir);
}

const format::AssetHeader& CausticAsset::header() const noexcept { return view().header(); }
std::size_t CausticAsset::sampleCount() const noexcept { return view().sampleCount(); }

CausticAsset::CausticAsset() = default;
CausticAsset::~CausticAsset() = default;
CausticAsset::CausticAsset(CausticAsset&&) noexcept = default;
CausticAsset& CausticAsset::operator=(CausticAsset&&) noexcept = default;

namespace {
format::PayloadCheck payloadCheck(const OpenOptions& o) {
  return o.verify == PayloadVerification::UpFront ? format::PayloadCheck::UpFront : format::PayloadCheck::Deferred;
}

// A shard holds some of a bake's light samples: no asset to look up until it is merged.
Status refuseShard(const format::AssetView& v) {
  if (!v.shard().present) return Status::success();
  return Status{format::ErrorCode::InvalidArgument, "this is shard " + std::to_string(v.shard().index + 1) + " of " +
                                                        std::to_string(v.shard().count) +
                                                        " of a bake, not an asset: join the shards with caustica merge"};
}
}  // namespace

Status CausticAsset::openFile(const std::string& path, const OpenOptions& options) noexcept {
  try {
    close();
    auto impl = std::make_unique<Impl>();
    if (Status s = format::AssetFile::open(path, impl->file, payloadCheck(options)); !s.ok()) return s;
    if (Status s = refuseShard(impl->file.view()); !s.ok()) return s;
    if (Status s = impl->init(impl->file.view(), options); !s.ok()) return s;
    impl_ = std::move(impl);
    return Status::success();
  } catch (const std::bad_alloc&) {
    return Status{format::ErrorCode::IoError, "out of memory opening an asset"};
  } catch (...) {
    return Status{format::ErrorCode::IoError, "cannot open an asset"};
  }
}

Status CausticAsset::openMemory(const void* data, std::size_t size, const OpenOptions& options) noexcept {
  try {
    close();
    if (data == nullptr && size > 0) return Status{format::ErrorCode::InvalidArgument, "null buffer"};
    auto impl = std::make_unique<Impl>();
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    if (Status s = format::AssetFile::fromBytes(std::vector<std::uint8_t>(bytes, bytes + size), impl->file, payloadCheck(options));
        !s.ok())
      return s;
    if (Status s = refuseShard(impl->file.view()); !s.ok()) return s;
    if (Status s = impl->init(impl->file.view(), options); !s.ok()) return s;
    impl_ = std::move(impl);
    return Status::success();
  } catch (...) {
    return Status{format::ErrorCode::IoError, "out of memory reading an asset buffer"};
  }
}

Status CausticAsset::openBorrowed(const void* data, std::size_t size, const OpenOptions& options) noexcept {
  try {
    close();
    if (data == nullptr && size > 0) return Status{format::ErrorCode::InvalidArgument, "null buffer"};
    auto impl = std::make_unique<Impl>();
    if (Status s = format::parseAsset(static_cast<const std::uint8_t*>(data), size, impl->borrowed, payloadCheck(options));
        !s.ok())
      return s;
    if (Status s = refuseShard(impl->borrowed); !s.ok()) return s;
    if (Status s = impl->init(impl->borrowed, options); !s.ok()) return s;
    impl_ = std::move(impl);
    return Status::success();
  } catch (...) {
    return Status{format::ErrorCode::IoError, "out of memory opening an asset buffer"};
  }
}

void CausticAsset::close() noexcept { impl_.reset(); }

bool CausticAsset::isOpen() const noexcept { return impl_ != nullptr; }

const format::AssetView& CausticAsset::view() const noexcept {
  static const format::AssetView empty;
  return impl_ ? *impl_->asset : empty;
}

std::uint64_t CausticAsset::id() const noexcept { return impl_ ? impl_->id : 0; }

Status CausticAsset::verifySample(std::uint32_t s) const noexcept {
  try {
    if (!impl_ || s >= view().sampleCount()) return Status{format::ErrorCode::InvalidArgument, "no such light sample"};
    if (impl_->sampleGood(s)) return Status::success();
    Status st = view().verifySample(s);
    // A sample the volume could not prepare (a compact one whose rebuild fails) though the format
    // checks pass.
    if (st.ok()) st = Status{format::ErrorCode::Corrupted, "corrupted: light sample " + std::to_string(s) + " does not decode"};
    return st;
  } catch (...) {
    return Status{format::ErrorCode::IoError, "out of memory"};
  }
}

CausticFrame CausticAsset::prepare(const glm::vec3& light_dir_world, const glm::mat4& object_to_world,
                                   const LookupOptions& options) const noexcept {
  return prepareSamples(light_dir_world, object_to_world, nullptr, nullptr, 0, options);
}

CausticFrame CausticAsset::preparePoint(const glm::vec3& light_position_world, const glm::mat4& object_to_world,
                                        const LookupOptions& options, const SpotCone* spot) const noexcept {
  if (!impl_) return CausticFrame{};
  // O and r_b in the world: the pose's uniform scale (prepare() refuses any other).
  const glm::vec3 O(object_to_world * glm::vec4(impl_->centre, 1.0f));
  const float scale = std::cbrt(std::fabs(glm::determinant(glm::mat3(object_to_world))));
  const glm::vec3 to_light = light_position_world - O;
  const float d2 = glm::dot(to_light, to_light);
  const float r_b = view().header().bounding_radius * scale;
  if (!(d2 > r_b * r_b) || !std::isfinite(d2)) {
    CausticFrame invalid;
    invalid.asset = impl_->id;
    invalid.options = options;
    return invalid;
  }
  CausticFrame frame = prepare(to_light, object_to_world, options);
  float profile = 1.0f;
  if (spot != nullptr) {
    // The spot's smoothstep profile at the direction from the light to O.
    const float c = glm::dot(glm::normalize(spot->axis), -to_light / std::sqrt(d2));
    const float t = std::clamp((c - spot->cos_outer) / std::max(spot->cos_inner - spot->cos_outer, 1e-6f), 0.0f, 1.0f);
    profile = t * t * (3.0f - 2.0f * t);
  }
  frame.falloff = profile / d2;
  return frame;
}

CausticFrame CausticAsset::prepareSamples(const glm::vec3& light_dir_world, const glm::mat4& object_to_world,
                                          const std::uint32_t* samples, const float* weights, int given,
                                          const LookupOptions& options) const noexcept {
  CausticFrame frame;
  frame.options = options;
  if (!impl_) return frame;
  const Impl& I = *impl_;
  frame.asset = I.id;
  // 1. World to object: uniform scale s, rotation R (a mirror allowed), translation t. Columns
  //    of one length within 0.1 % and orthogonal within 1e-3 (a float pose composed of a few
  //    products stays far inside); anything else would distort the stored light field.
  const glm::mat3 A(object_to_world);
  const float scale = std::cbrt(std::fabs(glm::determinant(A)));
  if (!(scale > 0.0f) || !std::isfinite(scale)) return frame;
  for (int c = 0; c < 3; ++c) {
    const float len = glm::length(A[c]);
    if (!(std::fabs(len - scale) <= 1e-3f * scale) || !(std::fabs(glm::dot(A[c], A[(c + 1) % 3])) <= 1e-3f * scale * scale)) {
      frame.non_uniform = true;
      return frame;
    }
  }
  const glm::mat3 R = A / scale;
  const glm::mat3 Rt = glm::transpose(R);
  const glm::vec3 t(object_to_world[3]);
  // Any non-zero finite light vector: scaled by its largest component first, so that neither
  // 1e30 nor 1e-30 over- or underflows the length.
  const float lmax = std::fmax(std::fabs(light_dir_world.x), std::fmax(std::fabs(light_dir_world.y), std::fabs(light_dir_world.z)));
  if (!(lmax > 0.0f) || !std::isfinite(lmax) || !std::isfinite(light_dir_world.x + light_dir_world.y + light_dir_world.z))
    return frame;
  glm::vec3 L = glm::normalize(Rt * glm::normalize(light_dir_world / lmax));
  // 2a. Outside the baked light domain: clamp to its edge (the frame says so).
  if (!insideDomain(view().domain(), L)) {
    L = clampToDomain(view().domain(), L);
    frame.clamped = true;
  }

  // 2. The samples to blend, their weights, and the rotation that maps the current light's
  //    configuration onto each sample's ([003] steps B-E).
  Pick picks[3];
  int count = 0;
  if (samples != nullptr) {
    // Given samples: geodesic assets only (a symmetric sample also needs its symmetry rotation;
    // a spherical-harmonic asset has no samples to choose).
    if (given < 1 || given > 3 || view().header().symmetry != format::Symmetry::None || format::harmonicOrder(view().header()) > 0)
      return frame;
    float total = 0.0f;
    for (int k = 0; k < given; ++k) {
      if (samples[k] >= view().sampleCount() || !(weights[k] >= 0.0f)) return frame;
      const auto& d = view().lights()[samples[k]].direction;
      const glm::vec3 Ls(d[0], d[1], d[2]);
      picks[k] = Pick{samples[k], weights[k], glm::mat3(1.0f)};
      if (options.method == LookupMethod::Rotated) picks[k].rotation = rotationBetween(L, Ls), picks[k].light = L;
      total += weights[k];
    }
    if (!(total > 0.0f) || !std::isfinite(total)) return frame;
    for (int k = 0; k < given; ++k) picks[k].weight /= total;
    count = given;
  } else {
    count = I.choice->pick(L, options.method, picks);
  }
  if (count == 0) return frame;

  // 3. Each sample's checksum, the first time it is used (OpenOptions).
  for (int k = 0; k < count; ++k)
    if (!I.sampleGood(picks[k].sample)) {
      frame.corrupted = true;
      return frame;
    }

  // 4. Per sample, compose the rotation with world-to-object into one affine map.
  const glm::vec3 O = I.centre;
  for (int k = 0; k < count; ++k) {
    const glm::mat3& rot = picks[k].rotation;
    const glm::mat3 sampleFromWorld = rot * Rt / scale;
    // rel = p' - O = rot (p_object - O), p_object = Rt (p - t) / s.
    glm::mat3 M = sampleFromWorld;
    glm::vec3 b = -(sampleFromWorld * t) - rot * O;
    I.volume->volumeFromRelative(M, b);  // the representation's own coordinates (a lattice: cells)
    frame.sample[k] = picks[k].sample;
    frame.weight[k] = picks[k].weight;
    frame.point[k] = M;
    frame.offset[k] = b;
    frame.normal[k] = rot * Rt;
    // Wavefront derivatives: the rotation vector a taking the sample's light onto the light it
    // stands for, in the sample's disk frame (a_u, a_v) (wavefront_lookup.h).
    frame.angle[k][0] = frame.angle[k][1] = 0.0f;
    if (I.volume->followsTheLight() && glm::dot(picks[k].light, picks[k].light) > 0.0f) {
      const auto& d = view().lights()[picks[k].sample].direction;
      const glm::vec3 Lm(d[0], d[1], d[2]);
      const glm::vec3 axis = glm::cross(Lm, picks[k].light);
      const float s = glm::length(axis);
      if (s > 1e-7f) {
        const glm::vec3 a = (std::atan2(s, glm::dot(Lm, picks[k].light)) / s) * axis;
        glm::vec3 u, v;
        wavefrontDiskFrame(Lm, u, v);
        frame.angle[k][0] = glm::dot(a, u);
        frame.angle[k][1] = glm::dot(a, v);
      }
    }
  }
  frame.centre_world = scale * (R * I.centre) + t;
  frame.world_per_object = scale;
  frame.light_object = L;
  frame.count = count;
  frame.valid = true;
  return frame;
}

glm::vec3 CausticAsset::sampleValue(std::uint32_t sample, const glm::vec3& p_object, const glm::vec3& n_object,
                                    const LookupOptions& options) const noexcept {
  if (!impl_ || sample >= view().sampleCount() || !impl_->sampleGood(sample)) return glm::vec3(0.0f);
  return impl_->volume->sampleValue(sample, p_object, n_object, options);
}

glm::vec3 CausticAsset::lookup(const CausticFrame& frame, const glm::vec3& p, const glm::vec3& n) const noexcept {
  if (!frame.valid || !impl_ || frame.asset != impl_->id) return glm::vec3(0.0f);  // a frame of another asset: no fetch
  return frame.falloff * impl_->volume->blend(frame, p, n);
}

bool CausticAsset::hasBeams() const noexcept { return impl_ && impl_->volume->hasBeams(); }

bool CausticAsset::frameBeams(const CausticFrame& frame, int k, std::vector<WaveBeam>& out) const noexcept {
  if (!frame.valid || !impl_ || frame.asset != impl_->id || k < 0 || k >= frame.count) return false;
  try {
    return impl_->volume->beams(frame, k, out);
  } catch (...) {
    return false;
  }
}

bool CausticAsset::frameBlendedBeams(const CausticFrame& frame, std::vector<WaveBeam>& out, double* fell_back) const noexcept {
  if (!frame.valid || !impl_ || frame.asset != impl_->id) return false;
  try {
    return impl_->volume->blendedBeams(frame, out, fell_back);
  } catch (...) {
    return false;
  }
}

int CausticAsset::fluenceAt(const CausticFrame& frame, const glm::vec3& p, FluenceSample out[CausticFrame::kMaxSamples]) const noexcept {
  if (!frame.valid || !impl_ || frame.asset != impl_->id || !view().hasFluence()) return 0;
  const Impl& I = *impl_;
  // Per sample: its volume coordinates, the fluence there, and the direction back in world space
  // (normal[k] is the orthonormal sample-from-world rotation, so its transpose inverts it).
  const float density = frame.falloff;  // F/E0 has no unit (track length per volume times Phi/E0, an area)
  for (int k = 0; k < frame.count; ++k) {
    const glm::vec3 v = frame.point[k] * p + frame.offset[k];
    glm::vec3 dir(0.0f);
    out[k].rgb = frame.weight[k] * density * I.volume->fluence(frame.sample[k], v, dir);
    const float len = glm::length(dir);
    out[k].dir = len > 0.0f ? glm::transpose(frame.normal[k]) * (dir / len) : glm::vec3(0.0f);
  }
  return frame.count;
}

float CausticAsset::fluenceStep(const CausticFrame& frame, const glm::vec3& p) const noexcept {
  if (!frame.valid || !impl_ || frame.asset != impl_->id) return 0.0f;  // a frame of another asset
  const float r = glm::length(p - frame.centre_world) / frame.world_per_object;
  return impl_->volume->cellLength(r) * frame.world_per_object;  // 0 without cells (a wavefront)
}

float CausticAsset::volumeReach() const noexcept { return impl_ ? impl_->volume->reach() : 0.0f; }

float CausticAsset::frameReach(const CausticFrame& frame) const noexcept { return header().volume_radius * frame.world_per_object; }

bool CausticAsset::lookupBatchIsSimd() noexcept { return gridLookupSimdAvailable(); }

void CausticAsset::lookupBatch(const CausticFrame& frame, const glm::vec3* p, const glm::vec3* n, glm::vec3* rgb,
                               std::size_t count) const noexcept {
  // The representation's fast path where it has one (a dense grid: eight points at a time where
  // the CPU can, equal to lookup() to the bit), the rest one by one.
  std::size_t done = 0;
  if (frame.valid && impl_ && frame.asset == impl_->id) done = impl_->volume->blendBatch(frame, p, n, rgb, count);
  for (std::size_t i = done; i < count; ++i) rgb[i] = lookup(frame, p[i], n[i]);
}

}  // namespace caustica
