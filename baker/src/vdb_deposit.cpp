// Sparse grid volume: accumulation in OpenVDB trees and the cook into bricks (vdb_deposit.h).
// OpenVDB is included here alone (and by the export command).
#include "caustica/baker/vdb_deposit.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Prune.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "caustica/baker/error.h"
#include "caustica/baker/fixed_point.h"
#include "caustica/baker/lattice_deposit.h"
#include "caustica/baker/photon_path.h"
#include "caustica/constants.h"
#include "caustica/format/brick_layout.h"
#include "caustica/octahedral.h"

namespace caustica {
namespace {

// Sums per voxel as 64-bit fixed point (fixed_point.h): the irradiance RGB and the luminance-
// weighted propagation direction. Leaves are 8^3 voxels: the runtime's bricks.
using SumVec = openvdb::math::Vec3<std::int64_t>;
using SumTree = openvdb::tree::Tree4<SumVec, 5, 4, 3>::Type;
using SumLeaf = SumTree::LeafNodeType;
static_assert(SumLeaf::DIM == format::kBrickEdge, "OpenVDB leaves must be the runtime's bricks");

constexpr int kEdge = int(format::kBrickEdge);

// The share of independent photons' noise that the coarsening test forgives (TileCook::detail).
// The baker's stratified photons are less noisy than independent ones, so the full allowance
// over-coarsens (glass ball, voxel 0.05, plane 2.5 behind: 3.1 % off the closed form against 0.7 %
// without); a quarter keeps that plane at 0.70 % and the asset 5x smaller (2.7 MB -> 0.54 MB),
// and takes the near-focus bake of RefinesTheFocusAndCoarsensTheRest from 105 to 21 MB at radius 3
// (to 3.3 MB with the prune allowance of TileCook::block).
constexpr double kStratifiedNoiseShare = 0.25;

struct FineVoxel {
  glm::vec3 rgb{0.0f};
  glm::vec3 dir{0.0f};   // luminance-weighted direction sum
  glm::vec3 frgb{0.0f};  // the fluence channel (kChannelFluence), and its direction sum
  glm::vec3 fdir{0.0f};
  [[nodiscard]] float lum() const { return (rgb.x + rgb.y + rgb.z) * (1.0f / 3.0f); }
  [[nodiscard]] float flum() const { return (frgb.x + frgb.y + frgb.z) * (1.0f / 3.0f); }
};

format::Cell toCell(const glm::vec3& rgb, const glm::vec3& dir) {
  format::Cell c;
  c.rgb[0] = rgb.x, c.rgb[1] = rgb.y, c.rgb[2] = rgb.z;
  const glm::u16vec2 e = encodeOctahedral(dir);
  c.dir[0] = e.x, c.dir[1] = e.y;
  return c;
}

// One tile of T^3 fine voxels (T = 8 * 2^(levels-1)) being cooked into bricks.
class TileCook {
 public:
  // `photon_g`: what one photon crossing a fine voxel adds to its g, Phi/E0 / h^2.
  TileCook(int tile_edge, const SparseCookSettings& s, bool fluence, double photon_g)
      : t_(tile_edge), s_(s), fluence_(fluence), photon_g_(photon_g), fine_(std::size_t(t_) * t_ * t_) {}
  FineVoxel& at(int x, int y, int z) { return fine_[(std::size_t(z) * t_ + y) * t_ + x]; }

  // Decides block (bx, by, bz) of level l (2^l leaves a side) in the tile; appends its bricks
  // (and their fluence cells to `fbricks`) and names them in `slot(x, y, z, entry)` (leaf
  // coordinates within the tile). With the fluence channel a block is coarsened only when both
  // channels pass the test.
  template <class SlotFn>
  void block(int l, int bx, int by, int bz, std::vector<format::Cell>& bricks, std::vector<format::Cell>& fbricks,
             VolumeStats& stats, SlotFn&& slot) {
    const int S = 1 << l, edge = kEdge * S;  // fine voxels a side
    const int x0 = bx * edge, y0 = by * edge, z0 = bz * edge;
    // 1. Nothing above the prune threshold here: the slots stay empty.
    double total = 0.0, ftotal = 0.0;
    for (int z = 0; z < edge; ++z)
      for (int y = 0; y < edge; ++y)
        for (int x = 0; x < edge; ++x) {
          total += at(x0 + x, y0 + y, z0 + z).lum();
          ftotal += at(x0 + x, y0 + y, z0 + z).flum();
        }
    if (!(total > 0.0) && !(ftotal > 0.0)) return;
    // 2. The level-l brick of box averages (and summed directions).
    coarse_.assign(format::kBrickCells, FineVoxel{});
    const float inv = 1.0f / float(S * S * S);
    for (int z = 0; z < edge; ++z)
      for (int y = 0; y < edge; ++y)
        for (int x = 0; x < edge; ++x) {
          const FineVoxel& f = at(x0 + x, y0 + y, z0 + z);
          FineVoxel& c = coarse_[std::size_t(((z / S) * kEdge + y / S) * kEdge + x / S)];
          c.rgb += f.rgb * inv;
          c.dir += f.dir;
          c.frgb += f.frgb * inv;
          c.fdir += f.fdir;
        }
    // 3. Keep it when the detail it drops (detail()) is within `coarsen` of its energy, plus the
    //    share of photon noise forgiven, plus `prune` per fine voxel: the prune threshold already
    //    counts E/E0 below it as nothing, so detail of less than that per voxel is no more than
    //    what pruning discards (and pruning's own edges, in dim light, are such detail). A leaf
    //    (l = 0) is kept as it is.
    const double pruned = double(s_.prune) * double(edge) * edge * edge;
    auto passes = [&](bool fluence, double energy) {
      const Detail d = detail(l, x0, y0, z0, fluence);
      return d.dropped <= double(s_.coarsen) * energy + kStratifiedNoiseShare * d.noise + pruned;
    };
    const bool coarse_ok = l > 0 && s_.coarsen > 0.0f && passes(false, total) && (!fluence_ || passes(true, ftotal));
    if (l > 0 && !coarse_ok) {
      for (int k = 0; k < 8; ++k)
        block(l - 1, 2 * bx + (k & 1), 2 * by + ((k >> 1) & 1), 2 * bz + ((k >> 2) & 1), bricks, fbricks, stats, slot);
      return;
    }
    const std::uint32_t id = std::uint32_t(bricks.size() / format::kBrickCells);
    for (const FineVoxel& c : coarse_) bricks.push_back(toCell(c.rgb, c.dir));
    if (fluence_)
      for (const FineVoxel& c : coarse_) fbricks.push_back(toCell(c.frgb, c.fdir));
    ++stats.bricks[std::size_t(l)];
    for (int z = 0; z < S; ++z)
      for (int y = 0; y < S; ++y)
        for (int x = 0; x < S; ++x) slot(bx * S + x, by * S + y, bz * S + z, format::slotEntry(id, std::uint32_t(l)));
  }

 private:
  // The detail the level-l brick drops: the sum, over the block's cells one level finer (l - 1,
  // the fine voxels for l = 1), of |box average - trilinear of coarse_ at its centre|, each
  // counted for the fine voxels it holds; of g or (`fluence`) of the fluence. Against the next
  // finer level rather than the finest voxels, as a wavelet detail test. And the part of it that
  // photon noise explains: a cell of 2^(l-1) voxels a side holding c is crossed by about
  // N = c 4^(l-1) / photon_g photons, so its average is off by sqrt(2/pi) c / sqrt(N) on average
  // for independent photons; kStratifiedNoiseShare of it is forgiven.
  struct Detail {
    double dropped = 0.0;
    double noise = 0.0;
  };
  Detail detail(int l, int x0, int y0, int z0, bool fluence) {
    const int S = 1 << l, child = S / 2, edge = kEdge * S, cells = 2 * kEdge;  // cells: level l-1 per side
    child_.assign(std::size_t(cells) * cells * cells, 0.0);
    const double per_child = 1.0 / double(child * child * child);
    for (int z = 0; z < edge; ++z)
      for (int y = 0; y < edge; ++y)
        for (int x = 0; x < edge; ++x) {
          const FineVoxel& f = at(x0 + x, y0 + y, z0 + z);
          child_[std::size_t(((z / child) * cells + y / child) * cells + x / child)] += double(fluence ? f.flum() : f.lum()) * per_child;
        }
    auto lum = [&](int i, int j, int k) {
      const FineVoxel& c = coarse_[std::size_t((std::clamp(k, 0, kEdge - 1) * kEdge + std::clamp(j, 0, kEdge - 1)) * kEdge +
                                               std::clamp(i, 0, kEdge - 1))];
      return fluence ? c.flum() : c.lum();
    };
    Detail d;
    const double child_voxels = double(child) * child * child, noise_per_sqrt_c = std::sqrt(2.0 / kPi * photon_g_) / double(child);
    for (int z = 0; z < cells; ++z)
      for (int y = 0; y < cells; ++y)
        for (int x = 0; x < cells; ++x) {
          // The child's centre in level-l cell units, coarse centres on integers.
          const float u = (float(x) + 0.5f) * 0.5f - 0.5f, v = (float(y) + 0.5f) * 0.5f - 0.5f, w = (float(z) + 0.5f) * 0.5f - 0.5f;
          const int i = int(std::floor(u)), j = int(std::floor(v)), k = int(std::floor(w));
          const float fu = u - float(i), fv = v - float(j), fw = w - float(k);
          float rec = 0.0f;
          for (int c = 0; c < 8; ++c) {
            const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
            rec += (dx ? fu : 1 - fu) * (dy ? fv : 1 - fv) * (dz ? fw : 1 - fw) * lum(i + dx, j + dy, k + dz);
          }
          const double c = child_[std::size_t((z * cells + y) * cells + x)];
          d.dropped += std::fabs(c - double(rec)) * child_voxels;
          d.noise += noise_per_sqrt_c * std::sqrt(std::max(c, 0.0)) * child_voxels;
        }
    return d;
  }

  int t_;
  SparseCookSettings s_;
  bool fluence_;
  double photon_g_;
  std::vector<FineVoxel> fine_;
  std::vector<FineVoxel> coarse_;
  std::vector<double> child_;  // detail()'s level l-1 box averages
};

}  // namespace

struct VdbDeposit::Trees {
  SumTree irradiance{SumVec(0)};
  SumTree direction{SumVec(0)};
  SumTree fluence{SumVec(0)};            // kChannelFluence only
  SumTree fluence_direction{SumVec(0)};
};

std::unique_ptr<VolumeBuilder> makeVdbBuilder(const VolumeDesc& v, const VolumeFrame& frame, format::AssetHeader& header) {
  // The finest voxel h = voxel * r_b; the cube covers at least the radius asked for, in whole
  // tiles of the coarsest bricks.
  const float r_b = frame.bound_radius;
  header.lod_levels = v.levels;
  const std::uint32_t align = format::brickAlignment(v.levels);
  const double cells = std::ceil(2.0 * double(v.radius) / double(v.voxel) / align) * align;
  if (cells > format::kMaxSparseResolution)
    throw Error("bake.volume: radius / voxel needs " + std::to_string(std::uint64_t(cells)) + " voxels a side, more than " +
                std::to_string(format::kMaxSparseResolution) + "; use a larger voxel");
  header.grid_resolution = std::uint32_t(cells);
  header.volume_radius = 0.5f * float(cells) * v.voxel * r_b;
  const float voxel = 2.0f * header.volume_radius / float(header.grid_resolution);
  return std::make_unique<VdbDeposit>(frame.centre - glm::vec3(header.volume_radius), voxel, header.grid_resolution,
                                      frame.centre, fluxPerPhoton(r_b, frame.photons),
                                      SparseCookSettings{v.prune, v.coarsen, v.levels, header.encoding,
                                                         format::cellSets(header) > 1});
}

VdbDeposit::VdbDeposit(const glm::vec3& lo, float h, std::uint32_t n, const glm::vec3& centre, double flux_per_photon,
                       const SparseCookSettings& cook)
    : trees_(std::make_unique<Trees>()),
      lattice_{lo, centre, h, 1.0f / h, int(n)},
      flux_per_photon_(flux_per_photon),
      deposit_scale_(flux_per_photon / (double(h) * h * h)),
      cook_(cook) {}

VdbDeposit::~VdbDeposit() = default;

std::unique_ptr<VolumeBuilder> VdbDeposit::emptyCopy() const {
  return std::make_unique<VdbDeposit>(lattice_.lo, lattice_.h, std::uint32_t(lattice_.n), lattice_.centre, flux_per_photon_, cook_);
}

void VdbDeposit::clear() {
  trees_->irradiance.clear();
  trees_->direction.clear();
  trees_->fluence.clear();
  trees_->fluence_direction.clear();
  updates_ = 0;
}

void VdbDeposit::segment(const glm::vec3& origin, const glm::vec3& dir, float length, const glm::vec3& weight,
                         const SegmentMedium* medium) {
  const glm::vec3 w = weight * float(deposit_scale_);
  const float lum_w = (w.x + w.y + w.z) * (1.0f / 3.0f);
  // The accessors cache the last leaf: a walk stays in one 8^3 leaf for several cells.
  openvdb::tree::ValueAccessor<SumTree> ia(trees_->irradiance), da(trees_->direction);
  openvdb::tree::ValueAccessor<SumTree> fa(trees_->fluence), fda(trees_->fluence_direction);
  auto add = [&](openvdb::tree::ValueAccessor<SumTree>& value, openvdb::tree::ValueAccessor<SumTree>& direction,
                 const openvdb::Coord& c, float k, const glm::vec3& t) {
    const openvdb::Index i = SumLeaf::coordToOffset(c);
    const LatticeDeposit d = latticeDeposit(w, lum_w, k, t, dir);  // the grid's six sums
    value.touchLeaf(c)->buffer().data()[i] += SumVec(d.value[0], d.value[1], d.value[2]);
    direction.touchLeaf(c)->buffer().data()[i] += SumVec(d.direction[0], d.direction[1], d.direction[2]);
  };
  walkGridSegment(lattice_, origin, dir, length, cook_.fluence, [&](int x, int y, int z, float k, float len, float t) {
    const openvdb::Coord c(x, y, z);
    if (k > 0.0f) add(ia, da, c, k, glm::vec3(1.0f));
    if (cook_.fluence) add(fa, fda, c, len, medium != nullptr ? medium->mean(t, t + len) : glm::vec3(1.0f));
    ++updates_;
  });
}

void VdbDeposit::add(const VolumeBuilder& other_builder) {
  const auto& other = static_cast<const VdbDeposit&>(other_builder);
  for (auto [dst, src] : {std::pair{&trees_->irradiance, &other.trees_->irradiance},
                          std::pair{&trees_->direction, &other.trees_->direction},
                          std::pair{&trees_->fluence, &other.trees_->fluence},
                          std::pair{&trees_->fluence_direction, &other.trees_->fluence_direction}}) {
    openvdb::tree::ValueAccessor<SumTree> acc(*dst);
    for (auto it = src->cbeginLeaf(); it; ++it) {
      SumLeaf* leaf = acc.touchLeaf(it->origin());
      const SumVec* from = it->buffer().data();
      SumVec* to = leaf->buffer().data();
      for (openvdb::Index i = 0; i < SumLeaf::SIZE; ++i) to[i] += from[i];
    }
  }
  updates_ += other.updates_;
}

void VdbDeposit::payload(std::vector<std::uint8_t>& payload, VolumeStats& stats) const {
  const SparseCookSettings& s = cook_;
  stats.cell_updates += updates_;
  const std::uint32_t levels = std::clamp<std::uint32_t>(s.levels, 1, format::kMaxLodLevels);
  const int n = lattice_.n;
  const int slots = n / kEdge;

  // 1. g per voxel; voxels below the prune threshold inactive, then the leaves left empty pruned.
  //    With the fluence channel a voxel stays when either channel reaches the threshold (the
  //    fluence, never below g, holds light travelling towards O that g does not count).
  auto sumsToRgb = [](const SumVec& v) {
    return openvdb::Vec3s(float(fromFixed(v[0])), float(fromFixed(v[1])), float(fromFixed(v[2])));
  };
  auto passes = [&](const openvdb::Vec3s& v) {
    return (v[0] + v[1] + v[2]) * (1.0f / 3.0f) >= s.prune && v[0] >= 0.0f && v[1] >= 0.0f && v[2] >= 0.0f;
  };
  openvdb::Vec3SGrid::Ptr g = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
  {
    openvdb::Vec3SGrid::Accessor ga = g->getAccessor();
    openvdb::tree::ValueAccessor<const SumTree> irr(trees_->irradiance), flu(trees_->fluence);
    const SumTree& leaves = s.fluence ? trees_->fluence : trees_->irradiance;  // the fluence's leaves hold g's
    for (auto it = leaves.cbeginLeaf(); it; ++it) {
      openvdb::Vec3SGrid::TreeType::LeafNodeType* out = ga.touchLeaf(it->origin());
      const SumLeaf* gl = irr.probeConstLeaf(it->origin());
      const SumLeaf* fl = s.fluence ? flu.probeConstLeaf(it->origin()) : nullptr;
      for (openvdb::Index i = 0; i < SumLeaf::SIZE; ++i) {
        const openvdb::Vec3s v = gl != nullptr ? sumsToRgb(gl->buffer().data()[i]) : openvdb::Vec3s(0.0f);
        if (passes(v) || (fl != nullptr && passes(sumsToRgb(fl->buffer().data()[i]))))
          out->setValueOn(i, v);
        else
          out->setValueOff(i, openvdb::Vec3s(0.0f));
      }
    }
  }
  openvdb::tools::pruneInactive(g->tree());
  stats.active_voxels += g->tree().activeVoxelCount();

  // 2. The tiles holding a leaf, in (z, y, x) order.
  const int tile_leaves = 1 << (levels - 1), tile_edge = kEdge * tile_leaves;
  std::map<std::tuple<int, int, int>, bool> tiles;
  for (auto it = g->tree().cbeginLeaf(); it; ++it) {
    const openvdb::Coord o = it->origin();
    tiles[{o.z() / tile_edge, o.y() / tile_edge, o.x() / tile_edge}] = true;
  }

  // 3. Each tile: its fine voxels, then the blocks from the coarsest level down.
  std::vector<std::uint32_t> index(std::size_t(slots) * slots * slots, format::kEmptySlot);
  std::vector<format::Cell> bricks, fbricks;
  TileCook tile(tile_edge, s, s.fluence, flux_per_photon_ / (double(lattice_.h) * lattice_.h));
  const auto& gt = g->tree();
  openvdb::tree::ValueAccessor<const SumTree> da(trees_->direction), fa(trees_->fluence), fda(trees_->fluence_direction);
  for (const auto& [key, unused] : tiles) {
    const auto [tz, ty, tx] = key;
    const int x0 = tx * tile_edge, y0 = ty * tile_edge, z0 = tz * tile_edge;
    for (int z = 0; z < tile_edge; ++z)
      for (int y = 0; y < tile_edge; ++y)
        for (int x = 0; x < tile_edge; ++x) tile.at(x, y, z) = FineVoxel{};
    for (int lz = 0; lz < tile_leaves; ++lz)
      for (int ly = 0; ly < tile_leaves; ++ly)
        for (int lx = 0; lx < tile_leaves; ++lx) {
          const openvdb::Coord o(x0 + lx * kEdge, y0 + ly * kEdge, z0 + lz * kEdge);
          const auto* leaf = gt.probeConstLeaf(o);
          if (leaf == nullptr) continue;
          const SumLeaf* dleaf = da.probeConstLeaf(o);
          const SumLeaf* fleaf = s.fluence ? fa.probeConstLeaf(o) : nullptr;
          const SumLeaf* fdleaf = s.fluence ? fda.probeConstLeaf(o) : nullptr;
          for (openvdb::Index i = 0; i < SumLeaf::SIZE; ++i) {
            if (!leaf->isValueOn(i)) continue;
            const openvdb::Coord c = SumLeaf::offsetToLocalCoord(i);
            FineVoxel& f = tile.at(lx * kEdge + c.x(), ly * kEdge + c.y(), lz * kEdge + c.z());
            const openvdb::Vec3s v = leaf->getValue(i);
            f.rgb = glm::vec3(v[0], v[1], v[2]);
            if (dleaf != nullptr) {
              const SumVec& d = dleaf->buffer().data()[i];
              f.dir = glm::vec3(float(fromFixed(d[0])), float(fromFixed(d[1])), float(fromFixed(d[2])));
            }
            if (fleaf != nullptr) {
              const openvdb::Vec3s fv = sumsToRgb(fleaf->buffer().data()[i]);
              f.frgb = glm::vec3(fv[0], fv[1], fv[2]);
            }
            if (fdleaf != nullptr) {
              const openvdb::Vec3s fd = sumsToRgb(fdleaf->buffer().data()[i]);
              f.fdir = glm::vec3(fd[0], fd[1], fd[2]);
            }
          }
        }
    const int sx0 = x0 / kEdge, sy0 = y0 / kEdge, sz0 = z0 / kEdge;
    tile.block(int(levels) - 1, 0, 0, 0, bricks, fbricks, stats, [&](int x, int y, int z, std::uint32_t entry) {
      index[(std::size_t(sz0 + z) * slots + std::size_t(sy0 + y)) * slots + std::size_t(sx0 + x)] = entry;
    });
  }
  bricks.insert(bricks.end(), fbricks.begin(), fbricks.end());  // the fluence cells after all the g cells
  format::encodeBrickPayload(std::uint32_t(slots), index, bricks, s.encoding, payload, s.fluence ? 2u : 1u);
}

}  // namespace caustica
