#include "image_metrics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "caustica/baker/error.h"

namespace caustica::cli {

ImageMetrics measureImage(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b, std::vector<glm::vec3>* signed_error) {
  double l1 = 0, l2 = 0, b1 = 0, b2 = 0, sa = 0, sb = 0, max_abs = 0, peak = 0;
  if (signed_error != nullptr) signed_error->assign(a.size(), glm::vec3(0.0f));
  for (std::size_t p = 0; p < a.size() && p < b.size(); ++p)
    for (int c = 0; c < 3; ++c) {
      const double x = a[p][c], y = b[p][c], d = x - y;
      l1 += std::fabs(d), l2 += d * d, b1 += std::fabs(y), b2 += y * y, sa += x, sb += y;
      max_abs = std::max(max_abs, std::fabs(d));
      peak = std::max(peak, std::fabs(y));
      if (signed_error != nullptr) (*signed_error)[p][c] = float(d);
    }
  const double n = double(std::min(a.size(), b.size())) * 3.0;
  ImageMetrics m;
  m.rel_l1 = b1 > 0 ? l1 / b1 : (l1 > 0 ? INFINITY : 0.0);
  m.rel_l2 = b2 > 0 ? std::sqrt(l2 / b2) : (l2 > 0 ? INFINITY : 0.0);
  m.max_abs = max_abs;
  m.psnr = l2 > 0 && peak > 0 ? 10.0 * std::log10(peak * peak / (l2 / n)) : INFINITY;
  m.energy_ratio = sb != 0 ? sa / sb : (sa == 0 ? 1.0 : INFINITY);
  return m;
}

Image blockMeans(const Image& in, int N) {
  if (N <= 1) return in;
  if (in.width % N != 0 || in.height % N != 0)
    throw Error("--block " + std::to_string(N) + " does not divide the images' " + std::to_string(in.width) + "x" +
                std::to_string(in.height) + " pixels");
  Image out;
  out.width = in.width / N, out.height = in.height / N;
  out.pixels.assign(std::size_t(out.width) * std::size_t(out.height), glm::vec3(0.0f));
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x)
      out.pixels[std::size_t(y / N) * std::size_t(out.width) + std::size_t(x / N)] +=
          in.pixels[std::size_t(y) * std::size_t(in.width) + std::size_t(x)] / float(N * N);
  return out;
}

nlohmann::ordered_json toJson(const ImageMetrics& m) {
  nlohmann::ordered_json j;
  j["rel_l1"] = m.rel_l1;
  j["rel_l2"] = m.rel_l2;
  j["max_abs"] = m.max_abs;
  j["psnr"] = m.psnr;
  j["energy_ratio"] = m.energy_ratio;
  return j;
}

}  // namespace caustica::cli
