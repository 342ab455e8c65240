#pragma once
// Beam footprints on a res x res pixel grid, splatted exactly in bands of rows: the machinery the
// light maps (wavefront_light_map.h on a plane, wavefront_mesh_light_map.h on a UV-mapped mesh)
// share. Footprints are added in lists, one a step (any threads at once, each its own list);
// bin() sorts them by the bands of rows they reach (a counting sort, in the order of the lists);
// splatBand(b) splats band b's footprints into its own rows (splatBeamFlux: each footprint's flux
// spread exactly over the pixels it covers, large ones by coverage accumulation), from any
// threads at once. The result has the same bits for any number of threads and any order of the
// calls. Buffers are kept from one use to the next (allocating only when a use needs more).
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "caustica/receiver_plane.h"

namespace caustica {

class FootprintBands {
 public:
  struct Footprint {
    glm::vec2 p[3];   // continuous pixel coordinates (x right, y down)
    glm::vec3 flux;   // spread over the triangle p: pixel (x, y) gets flux * overlap / area / pixel_area
  };
  static constexpr int kMaxLists = 8;
  // The default bands of res rows: one per 16 rows. A footprint is set up once in every band it
  // reaches, and the light spread far behind a caster makes footprints of tens of rows: on the
  // demo bunny's 256^2 map (one thread) 64 bands splat in 82 ms, 16 in 58 ms, 8 in 52 ms; 16
  // rows a band still gives a thread pool of 16 a band each.
  static constexpr int kRowsPerBand = 16;
  [[nodiscard]] static int defaultBands(int res) noexcept { return res < 1 ? 1 : (res + kRowsPerBand - 1) / kRowsPerBand; }
  // Starts a use: `lists` lists (1..kMaxLists), emptied; `bands` bands of rows (clamped to
  // 1..res; 0 or less: defaultBands(res)). False for res < 1 or a list count out of range.
  [[nodiscard]] bool begin(int res, int bands, int lists) noexcept;
  // List k, to fill between begin() and bin() (one thread a list); left as it is from bin() to the
  // next begin(): the bands point into it.
  [[nodiscard]] std::vector<Footprint>& list(int k) noexcept { return lists_[k]; }
  // Each footprint listed in the bands of rows it reaches. False when out of memory.
  [[nodiscard]] bool bin() noexcept;
  // Overwrites rows of band b of `image` (res x res): the splat of its footprints, a pixel's
  // flux over grid.pixelArea() (the receiver's area of one pixel; grid.res must be res()).
  void splatBand(int b, const ReceiverPlane& grid, glm::vec3* image) noexcept;
  [[nodiscard]] int res() const noexcept { return res_; }
  [[nodiscard]] int bands() const noexcept { return bands_; }
  void bandRows(int b, int& row_begin, int& row_end) const noexcept {
    row_begin = res_ * b / bands_, row_end = res_ * (b + 1) / bands_;
  }
  [[nodiscard]] std::size_t count() const noexcept { return count_; }  // footprints binned
  [[nodiscard]] std::size_t bytes() const noexcept;

 private:
  int res_ = 1, bands_ = 1, lists_used_ = 0;
  std::vector<Footprint> lists_[kMaxLists];
  std::size_t count_ = 0;                              // footprints in the lists at bin()
  std::vector<std::uint32_t> start_, fill_;            // band b's: listed_[start_[b] .. start_[b + 1]); fill_ the sort's cursor
  std::vector<const Footprint*> listed_;               // into the lists, which stay untouched until begin()
  std::vector<glm::dvec3> coverage_;                   // coverageBufferSize(res)
};

}  // namespace caustica
