// The live mode's splats: the runtime's characteristic-equation evaluation (wavefront_splat.h),
// run in parallel with TBB.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

#include "caustica/coverage_accumulation.h"
#include "caustica/live/live_frame.h"

namespace caustica::live {
namespace {

// The splat's chunk buffers, kept between frames: at 256^2 a frame's fresh buffers cost more in
// page faults than its whole splat. At most one frame's worth is kept, of the latest size.
template <class T>
class BufferPool {
 public:
  std::unique_ptr<T[]> take(std::size_t size) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (size == size_ && !free_.empty()) {
        std::unique_ptr<T[]> b = std::move(free_.back());
        free_.pop_back();
        return b;
      }
    }
    return std::unique_ptr<T[]>(new T[size]);  // uninitialised: the caller clears what it uses
  }
  void give(std::unique_ptr<T[]> buffer, std::size_t size) {
    if (!buffer) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (size != size_) free_.clear(), size_ = size;
    if (free_.size() < kKeep) free_.push_back(std::move(buffer));
  }

 private:
  static constexpr std::size_t kKeep = 8;
  std::mutex mutex_;
  std::size_t size_ = 0;
  std::vector<std::unique_ptr<T[]>> free_;
};
BufferPool<glm::vec3> g_images;       // the vertex splat's
BufferPool<glm::dvec3> g_coverage;    // the flux splat's

}  // namespace

std::vector<glm::vec3> splatRayGrid(const RayGrid& grid, const ReceiverPlane& plane, const LiveSettings& settings) {
  const int m = grid.m, res = plane.res;
  std::vector<ReceiverHit> hits(grid.rays.size());
  std::vector<glm::vec3> intensity(settings.splat == Splat::Vertex ? grid.rays.size() : 0, glm::vec3(0.0f));  // the vertex splat's
  tbb::parallel_for(tbb::blocked_range<int>(0, m), [&](const tbb::blocked_range<int>& rows) {
    for (int j = rows.begin(); j != rows.end(); ++j)
      for (int i = 0; i < m; ++i) {
        const std::size_t k = std::size_t(j) * std::size_t(m) + std::size_t(i);
        hits[k] = hitReceiver(grid.at(i, j), plane);
        if (settings.splat == Splat::Vertex) intensity[k] = rayIntensity(grid, i, j, plane, settings.epsilon);
      }
  });
  // Fixed chunks of grid rows, each into a buffer of its own, added in chunk order: the same bits
  // for any thread count. The flux splat writes coverage buffers (coverage_accumulation.h: a large
  // footprint costs its perimeter, not its area), the vertex splat images. A chunk writes only the
  // image rows its rays' hits span, and only those rows of its buffer are cleared and added.
  constexpr int kChunks = 8;
  const bool flux = settings.splat == Splat::Flux;
  const std::size_t stride = flux ? std::size_t(res + 2) : std::size_t(res), size = stride * std::size_t(res);
  struct Chunk {
    std::unique_ptr<glm::vec3[]> image;      // vertex splat
    std::unique_ptr<glm::dvec3[]> coverage;  // flux splat
    int y0 = 0, y1 = -1;                     // the image rows it writes
  };
  std::vector<Chunk> chunks(kChunks);
  tbb::parallel_for(0, kChunks, [&](int c) {
    Chunk& chunk = chunks[std::size_t(c)];
    const int j_begin = (m - 1) * c / kChunks, j_end = (m - 1) * (c + 1) / kChunks;
    // 1. The rows its triangles and photons can reach: those of its rays' hits.
    float lo = INFINITY, hi = -INFINITY;
    for (int j = j_begin; j <= std::min(j_end, m - 1); ++j)
      for (int i = 0; i < m; ++i)
        if (const ReceiverHit& h = hits[std::size_t(j) * std::size_t(m) + std::size_t(i)]; h.ok) lo = std::min(lo, h.y), hi = std::max(hi, h.y);
    if (!(lo <= hi) || hi < 0.0f || lo >= float(res)) return;
    chunk.y0 = std::max(0, int(std::floor(lo))), chunk.y1 = std::min(res - 1, int(std::floor(hi)));
    // 2. Its buffer (kept from earlier frames: fresh pages cost more than the splat), those rows cleared.
    const std::size_t first = std::size_t(chunk.y0) * stride, last = std::size_t(chunk.y1 + 1) * stride;
    if (flux) {
      chunk.coverage = g_coverage.take(size);
      std::fill(chunk.coverage.get() + first, chunk.coverage.get() + last, glm::dvec3(0.0));
    } else {
      chunk.image = g_images.take(size);
      std::fill(chunk.image.get() + first, chunk.image.get() + last, glm::vec3(0.0f));
    }
    splatRows(grid, plane, settings.splat, hits.data(), intensity.data(), j_begin, j_end, chunk.image.get(), settings.non_beams,
              chunk.coverage.get());
  });
  std::vector<glm::vec3> out(std::size_t(res) * std::size_t(res), glm::vec3(0.0f));
  for (Chunk& chunk : chunks) {
    if (chunk.y1 < chunk.y0) continue;
    if (flux) {
      resolveCoverage(chunk.coverage.get(), res, chunk.y0, chunk.y1 + 1, out.data());
    } else {
      for (std::size_t p = std::size_t(chunk.y0) * stride; p < std::size_t(chunk.y1 + 1) * stride; ++p) out[p] += chunk.image[p];
    }
    g_coverage.give(std::move(chunk.coverage), size);
    g_images.give(std::move(chunk.image), size);
  }
  return out;
}

std::vector<glm::vec3> evaluatePoints(const RayGrid& grid, const std::vector<glm::vec3>& points,
                                      const std::vector<glm::vec3>& normals, const LiveSettings& settings) {
  std::vector<glm::vec3> out(points.size(), glm::vec3(0.0f));
  tbb::parallel_for(std::size_t(0), points.size(), [&](std::size_t k) {
    out[k] = evaluatePoint(grid, points[k], normals[k], settings.splat, settings.epsilon);
  });
  return out;
}

}  // namespace caustica::live
