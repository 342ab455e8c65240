#include "caustica/baker/receiver_reference.h"

#include "caustica/baker/error.h"
#include "caustica/baker/fixed_point.h"
#include "caustica/baker/photon_loop.h"

namespace caustica {
namespace {

// Bins each post-event segment's crossing of the receiver's front side and absorbs the photon.
struct ReceiverSink {
  const ReceiverPlane& plane;
  double scale;                     // (Phi/E0) / pixel area
  std::vector<std::int64_t>& acc;   // res^2 x 3, fixed point
  std::uint64_t hits = 0;

  bool segment(const glm::vec3& o, const glm::vec3& d, float length, const glm::vec3& w) {
    const float denom = glm::dot(d, plane.normal);
    if (!(denom < 0.0f)) return true;  // travelling away from the front side
    const float t = glm::dot(plane.centre - o, plane.normal) / denom;
    if (!(t >= 0.0f && t < length)) return true;
    int i, j;
    if (!plane.pixelOf(o + t * d, i, j)) return true;  // beside the square: the photon goes on
    std::int64_t* px = &acc[3 * (std::size_t(j) * plane.res + i)];
    px[0] += toFixed(scale * w.x);
    px[1] += toFixed(scale * w.y);
    px[2] += toFixed(scale * w.z);
    ++hits;
    return false;
  }
};

// Every photon of `source` traced and binned; the pixels' sums in fixed point, so the image is the
// same for any thread count.
template <class Source>
ReferenceImage trace(const Caster& caster, const PathSettings& path, const Source& source, const ReceiverPlane& plane,
                     std::uint64_t photons, std::uint64_t seed, int threads, BakeObserver* observer) {
  const double scale = source.fluxPerPhoton() / double(plane.pixelArea());
  const std::size_t n_acc = std::size_t(plane.res) * plane.res * 3;

  struct Local {
    std::vector<std::int64_t> acc;
    PhotonStats stats;
    std::uint64_t hits = 0;
  };
  tbb::enumerable_thread_specific<Local> locals([&] { return Local{std::vector<std::int64_t>(n_acc, 0), {}, 0}; });
  forEachPhoton(caster, path, source, photons, seed, threads, observer, locals, [&](Local& local, std::uint64_t, auto&& trace) {
    ReceiverSink sink{plane, scale, local.acc};
    trace(sink);
    local.hits += sink.hits;
  });

  // Integer sums: thread order does not matter.
  std::vector<std::int64_t> total(n_acc, 0);
  ReferenceImage image;
  for (const Local& l : locals) {
    for (std::size_t k = 0; k < n_acc; ++k) total[k] += l.acc[k];
    image.stats += l.stats;
    image.photons_on_receiver += l.hits;
  }
  image.pixels.resize(std::size_t(plane.res) * plane.res);
  for (std::size_t p = 0; p < image.pixels.size(); ++p)
    image.pixels[p] = glm::vec3(float(fromFixed(total[3 * p])), float(fromFixed(total[3 * p + 1])),
                                float(fromFixed(total[3 * p + 2])));
  return image;
}

}  // namespace

ReferenceImage traceReference(const Caster& caster, const PathSettings& path, const glm::vec3& light_object,
                              const ReceiverPlane& plane, std::uint64_t photons, std::uint64_t seed, int threads,
                              BakeObserver* observer) {
  const CasterGeometry& g = caster.geometry();
  const PhotonSource source(light_object, g.bound_centre, g.bound_radius, photons, seed, 0xFFFFFFFFull);
  return trace(caster, path, source, plane, photons, seed, threads, observer);
}

ReferenceImage traceReferencePoint(const Caster& caster, const PathSettings& path, const glm::vec3& light_position_object,
                                   const ReceiverPlane& plane, std::uint64_t photons, std::uint64_t seed, int threads,
                                   BakeObserver* observer) {
  const CasterGeometry& g = caster.geometry();
  if (!(glm::length(light_position_object - g.bound_centre) > g.bound_radius))
    throw Error("the point light is inside the caster's bounding sphere", Error::Kind::Input);
  const PointPhotonSource source(light_position_object, g.bound_centre, g.bound_radius, photons, seed, 0xFFFFFFFFull);
  return trace(caster, path, source, plane, photons, seed, threads, observer);
}

}  // namespace caustica
