#pragma once
// The radial side of a shell volume (shell_volume.cpp, harmonic_volume.cpp): which two shells hold
// a distance r from O and how far between them, and the local radial spacing. Internal to the runtime.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace caustica {

// radii[inner] <= r <= radii[outer], outer = inner + 1 (both the one shell when there is one),
// and t the linear weight of the outer shell. r within [radii.front(), radii.back()].
struct ShellBracket {
  std::size_t inner = 0, outer = 0;
  float t = 0.0f;
};
[[nodiscard]] inline ShellBracket bracketShells(const std::vector<float>& radii, float r) noexcept {
  std::size_t i = std::size_t(std::upper_bound(radii.begin(), radii.end(), r) - radii.begin());
  i = std::min(std::max<std::size_t>(i, 1), radii.size() - 1) - 1;  // radii[i] <= r <= radii[i+1]
  const std::size_t i1 = std::min(i + 1, radii.size() - 1);
  return ShellBracket{i, i1, i1 > i ? (r - radii[i]) / (radii[i1] - radii[i]) : 0.0f};
}

// The radial spacing of the two shells around r (geometric spacing: r (q - 1)), or the innermost
// one's radius inside it.
[[nodiscard]] inline float shellSpacing(const std::vector<float>& radii, float r) noexcept {
  std::size_t i = std::size_t(std::upper_bound(radii.begin(), radii.end(), r) - radii.begin());
  i = std::min(std::max<std::size_t>(i, 1), radii.size() - 1);
  return radii.size() > 1 ? radii[i] - radii[i - 1] : radii[0];
}

}  // namespace caustica
