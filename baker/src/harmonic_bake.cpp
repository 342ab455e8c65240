// A spherical-harmonic asset (encoding sh_half; harmonic_fit.h): every light sample of the plan
// baked as float cells, one after another, each added into the fit's coefficients of every cell
// at once, then the coefficients written as the asset's one payload.
#include <chrono>
#include <cstring>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "caustica/baker/baker.h"
#include "caustica/baker/error.h"
#include "caustica/baker/harmonic_fit.h"
#include "caustica/format/asset_writer.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/octahedral.h"

namespace caustica {

void checkHarmonicPlan(const BakePlan& plan) {
  if (format::harmonicOrder(plan.header) == 0) return;
  if (plan.header.symmetry != format::Symmetry::None)
    throw Error("\"encoding\": \"sh\" fits the light over every direction of a caster without symmetry; this caster's is " +
                std::string(plan.header.symmetry == format::Symmetry::Sphere ? "spherical" : "axial") +
                ": set bake.symmetry \"none\" (or bake the symmetric asset, which needs no fit)");
  if (plan.adaptive || plan.scene.bake.domain.type != format::DomainType::Sphere)
    throw Error("\"encoding\": \"sh\" fits uniform light samples of the whole sphere: no light domain, no adaptive samples");
}

BakeSummary Baker::bakeHarmonics(const std::string& path, BakeObserver* observer) {
  const auto start = std::chrono::steady_clock::now();
  const format::AssetHeader& h = plan_.header;
  // 1. The fit's matrix from the light directions (object space).
  std::vector<glm::dvec3> directions;
  for (const format::LightSample& l : plan_.lights) directions.emplace_back(l.direction[0], l.direction[1], l.direction[2]);
  const HarmonicFit fit(int(format::harmonicOrder(h)), directions);
  const std::size_t K = std::size_t(fit.coefficients()), cells = std::size_t(format::cellsPerSample(h));

  // 2. Each sample's cells into the coefficients: per cell c and coefficient k,
  //    a_ck += P[k][s] (r, g, b, lum w_x, lum w_y, lum w_z), w the cell's mean direction and lum
  //    its luminance (the quantities the lookup interpolates linearly). Cells are independent, so
  //    the sums (in sample order) do not depend on the thread count.
  std::vector<float> coefficients(cells * K * 6, 0.0f);
  BakeSummary summary;
  summary.photons_per_sample = plan_.photons;
  std::vector<format::Cell> sample;
  tbb::task_arena arena(plan_.threads);
  for (std::size_t s = 0; s < plan_.lights.size(); ++s) {
    bakeSample(std::uint32_t(s), sample, summary.stats, observer);
    if (sample.size() != cells) throw Error("a light sample of the wrong size");
    std::vector<float> weights(K);  // P[k][s], the sample's share of each coefficient
    for (std::size_t k = 0; k < K; ++k) weights[k] = float(fit.weight(int(k), s));
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells, 4096), [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t c = range.begin(); c != range.end(); ++c) {
          const format::Cell& cell = sample[c];
          const float lum = (cell.rgb[0] + cell.rgb[1] + cell.rgb[2]) * (1.0f / 3.0f);
          if (!(lum > 0.0f)) continue;  // adds nothing
          const glm::vec3 w = decodeOctahedral(cell.dir[0], cell.dir[1]) * lum;
          const float f[6] = {cell.rgb[0], cell.rgb[1], cell.rgb[2], w.x, w.y, w.z};
          float* a = &coefficients[c * K * 6];
          for (std::size_t k = 0; k < K; ++k)
            for (int ch = 0; ch < 6; ++ch) a[k * 6 + ch] += weights[k] * f[ch];
        }
      });
    });
  }

  // 3. The coefficients as half floats, cell-major: the asset's one payload, under the one light
  //    table entry (geodesic vertex 0) that the format asks of it.
  std::vector<std::uint8_t> payload(coefficients.size() * 2);
  for (std::size_t i = 0; i < coefficients.size(); ++i) {
    const std::uint16_t v = format::floatToHalf(coefficients[i]);
    std::memcpy(&payload[2 * i], &v, 2);
  }
  format::AssetMetadata meta = metadata({plan_.lights[0]});
  format::AssetWriter writer;
  writer.keepPartial(false);
  if (format::Status st = writer.open(path, meta, format::WriteMode::Fresh); !st.ok()) throw Error(st.message, Error::Kind::Io);
  if (format::Status st = writer.writeEncodedSample(0, payload.data(), payload.size()); !st.ok()) throw Error(st.message, Error::Kind::Io);
  if (format::Status st = writer.finish(); !st.ok()) throw Error(st.message, Error::Kind::Io);
  summary.samples = std::uint32_t(plan_.lights.size());
  summary.bytes = writer.bytesWritten();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace caustica
