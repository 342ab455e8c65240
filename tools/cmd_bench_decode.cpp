// caustica bench decode ASSET: what a light sample costs on its first use, one thread, one JSON
// line. For a compact wavefront asset (encoding 4) the decode into the half form the lookups read
// (wavefront_compact.h: zstd streams, rays, ghosts, tree), against the baseline measured in the
// same run: the first use of the same sample stored half, its checksum and its deep check
// (format::parseWavefrontPayload), what an engine pays for an uncompressed sample. Medians over
// the samples (each decoded --repeats times, its fastest kept: the machine's noise is not the
// decode's). For other assets only the baseline.
//   decode_ms_median, decode_ms_max   the compact decode per sample, each into a fresh output
//                                      kept until the sample's timings are done, as the runtime
//                                      keeps every decoded sample (reusing one output would time
//                                      the allocator's trimming and the first touch of new pages
//                                      instead: twice the runtime's cost on this project's VMs)
//   streams_ms_median                  of which its streams into integers (format::parseCompactWavefront)
//   half_first_use_ms_median          the baseline
//   stored_bytes_mean, decoded_bytes_mean, decoded_vs_stored
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <nlohmann/json.hpp>

#include "caustica/baker/error.h"
#include "caustica/format/crc32.h"
#include "caustica/format/wavefront_layout.h"
#include "caustica/internal/asset_view.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_compact.h"
#include "commands.h"
#include "scene_options.h"

namespace caustica::cli {
namespace {

template <class F>
double fastestMs(int repeats, F&& f) {
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto a = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
  }
  return best;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

Run addBenchDecode(CLI::App& app) {
  struct Options {
    std::string asset;
    std::size_t samples = 32;
    int repeats = 3;
  };
  auto o = std::make_shared<Options>();
  app.add_option("asset", o->asset, "asset file (.caustic)")->required();
  app.add_option("--samples", o->samples, "light samples timed, spread evenly over the asset")->check(CLI::Range(std::size_t(1), std::size_t(1) << 20));
  app.add_option("--repeats", o->repeats, "decodes per sample (the fastest is kept)")->check(CLI::Range(1, 100));
  return [o]() {
    CausticAsset asset;
    if (Status s = asset.openFile(o->asset); !s.ok()) throw Error(s.message);
    const format::AssetView& view = assetView(asset);
    const format::AssetHeader& h = view.header();
    if (h.volume_type != format::VolumeType::Wavefront)
      throw Error("bench decode times wavefront samples; '" + o->asset + "' is a " + volumeTypeName(h.volume_type) + " asset");
    const bool compact = h.encoding == format::Encoding::CompactWave;
    format::AssetHeader half = h;
    half.encoding = format::recordEncoding(h.encoding);
    const std::size_t n = std::min(o->samples, view.sampleCount());
    std::vector<double> decode, streams, first_use;
    std::vector<std::vector<std::uint8_t>> outputs;  // each decode's own, freed after the sample's timings
    double stored = 0.0, decoded = 0.0;
    std::vector<std::uint8_t> bytes;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t s = k * view.sampleCount() / n;
      const std::uint8_t* data = view.payloadBytes(s);
      const std::uint64_t size = view.payloadSize(s);
      // 1. The compact decode (or, for a half or float asset, its payload as it is).
      if (compact) {
        streams.push_back(fastestMs(o->repeats, [&] {
          format::CompactWavefront w;
          if (format::Status st = format::parseCompactWavefront(data, size, h, &w); !st.ok()) throw Error(st.message);
        }));
        decode.push_back(fastestMs(o->repeats, [&] {
          outputs.emplace_back();
          if (format::Status st = decodeCompactWavefront(data, size, h, outputs.back()); !st.ok()) throw Error(st.message);
        }));
        bytes = std::move(outputs.back());
        outputs.clear();
      } else {
        bytes.assign(data, data + size);
      }
      stored += double(size), decoded += double(bytes.size());
      // 2. The baseline: a half sample's first use, its checksum and deep check.
      first_use.push_back(fastestMs(o->repeats, [&] {
        volatile std::uint32_t crc = format::crc32(bytes.data(), bytes.size());
        (void)crc;
        format::WavefrontPayload w;
        if (format::Status st = format::parseWavefrontPayload(bytes.data(), bytes.size(), half, w); !st.ok()) throw Error(st.message);
      }));
    }
    nlohmann::ordered_json j;
    j["asset"] = o->asset;
    j["encoding"] = compact ? "compact" : half.encoding == format::Encoding::HalfRgbOct16 ? "half" : "float";
    j["samples"] = n;
    j["stored_bytes_mean"] = stored / double(n);
    j["decoded_bytes_mean"] = decoded / double(n);
    j["decoded_vs_stored"] = decoded / stored;
    if (compact) {
      j["decode_ms_median"] = median(decode);
      j["decode_ms_max"] = *std::max_element(decode.begin(), decode.end());
      j["streams_ms_median"] = median(streams);
    }
    j["half_first_use_ms_median"] = median(first_use);
    if (compact) j["decode_vs_half_first_use"] = median(decode) / median(first_use);
    std::printf("%s\n", j.dump().c_str());
    return 0;
  };
}

}  // namespace caustica::cli
