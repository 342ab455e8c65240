#pragma once
// The error of an image against a reference (`caustica compare`, `caustica view`): over every
// pixel and channel, rel_l1 = sum|a - b| / sum|b|, rel_l2 = ||a - b|| / ||b||, the largest
// |a - b|, the PSNR against the reference's peak and energy_ratio = sum a / sum b.
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "image_io.h"

namespace caustica::cli {

struct ImageMetrics {
  double rel_l1 = 0.0, rel_l2 = 0.0, max_abs = 0.0, psnr = 0.0, energy_ratio = 1.0;
};

// `a` and `b` of the same size; `signed_error` (may be null) gets a - b per pixel.
[[nodiscard]] ImageMetrics measureImage(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b,
                                        std::vector<glm::vec3>* signed_error = nullptr);

// Each N x N block's mean (compare --block, view --block); Error unless N divides both sides.
[[nodiscard]] Image blockMeans(const Image& in, int N);

// {"rel_l1": .., "rel_l2": .., "max_abs": .., "psnr": .., "energy_ratio": ..}
[[nodiscard]] nlohmann::ordered_json toJson(const ImageMetrics& m);

}  // namespace caustica::cli
