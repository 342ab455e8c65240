#include "caustica/baker/shell_deposit.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "caustica/baker/fixed_point.h"
#include "caustica/baker/photon_path.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/octahedral.h"

namespace caustica {

std::vector<float> shellRadii(float bound_radius, float volume_radius, std::uint32_t shells) {
  const double r_out = double(volume_radius) * bound_radius;
  const double r_in = 0.25 * std::min(double(bound_radius), r_out);
  std::vector<float> radii(shells);
  for (std::uint32_t i = 0; i < shells; ++i) {
    const double f = shells > 1 ? double(i) / double(shells - 1) : 1.0;
    radii[i] = float(r_in * std::pow(r_out / r_in, f));
  }
  radii.back() = float(r_out);
  return radii;
}

std::unique_ptr<VolumeBuilder> makeShellBuilder(const VolumeDesc& desc, const VolumeFrame& frame, format::AssetHeader& header,
                                                std::vector<float>& shell_radii) {
  header.shell_count = desc.shells;
  header.shell_level = desc.level;
  header.volume_radius = desc.radius * frame.bound_radius;
  shell_radii = shellRadii(frame.bound_radius, desc.radius, desc.shells);
  // Phi/E0 of a photon over r_b^2: pi / N, dimensionless.
  return std::make_unique<ShellDeposit>(frame.centre, frame.bound_radius, shell_radii,
                                        std::make_shared<const GeodesicSphere>(desc.level),
                                        fluxPerPhoton(1.0f, frame.photons), header.encoding, format::cellSets(header) > 1);
}

ShellDeposit::ShellDeposit(const glm::vec3& centre, float bound_radius, std::vector<float> radii,
                           std::shared_ptr<const GeodesicSphere> sphere, double photon_share, format::Encoding encoding,
                           bool fluence)
    : DenseVolumeBuilder(encoding),
      centre_(centre),
      bound_radius_(bound_radius),
      radii_(std::move(radii)),
      sphere_(std::move(sphere)),
      share_(photon_share),
      vertices_(sphere_->vertices().size()),
      fluence_(fluence),
      stride_(fluence ? 12 : 6),
      acc_(radii_.size() * vertices_ * stride_, 0) {}

std::unique_ptr<VolumeBuilder> ShellDeposit::emptyCopy() const {
  return std::make_unique<ShellDeposit>(centre_, bound_radius_, radii_, sphere_, share_, encoding_, fluence_);
}

void ShellDeposit::clear() {
  std::fill(acc_.begin(), acc_.end(), 0);
  updates_ = 0;
}

void ShellDeposit::add(const VolumeBuilder& other_builder) {
  const auto& other = static_cast<const ShellDeposit&>(other_builder);
  for (std::size_t i = 0; i < acc_.size(); ++i) acc_[i] += other.acc_[i];
  updates_ += other.updates_;
}

void ShellDeposit::segment(const glm::vec3& origin, const glm::vec3& dir, float length, const glm::vec3& weight,
                           const SegmentMedium* medium) {
  // |o + t d|^2 = r^2 with o = origin - O: the outward crossing is the larger root
  // t = -b + sqrt(b^2 - c), b = o . d, c = |o|^2 - r^2; counted when it lies in [0, length).
  const glm::dvec3 o = glm::dvec3(origin - centre_);
  const glm::dvec3 d = glm::dvec3(dir);
  const double b = glm::dot(o, d);
  const glm::dvec3 oxd = glm::cross(o, d);
  const double closest2 = glm::dot(oxd, oxd);  // squared distance of the line from O
  const glm::dvec3 w = glm::dvec3(weight) * share_;
  const double lum = (w.x + w.y + w.z) * (1.0 / 3.0);
  // The six sums of one crossing at q, weighted f, to the three vertices around it.
  auto add = [&](std::size_t shell, const glm::dvec3& q, double f, std::size_t set, const glm::dvec3& tr = glm::dvec3(1.0)) {
    const GeodesicSphere::Location loc = sphere_->locate(glm::vec3(q));
    for (int k = 0; k < 3; ++k) {
      std::int64_t* a = &acc_[stride_ * (shell * vertices_ + loc.vertex[k]) + 6 * set];
      const double fk = f * loc.weight[k];
      a[0] += toFixed(w.x * tr.x * fk);
      a[1] += toFixed(w.y * tr.y * fk);
      a[2] += toFixed(w.z * tr.z * fk);
      const double lum_t = (tr.x + tr.y + tr.z) / 3.0;
      a[3] += toFixed(lum * lum_t * fk * d.x);
      a[4] += toFixed(lum * lum_t * fk * d.y);
      a[5] += toFixed(lum * lum_t * fk * d.z);
    }
  };
  for (std::size_t s = 0; s < radii_.size(); ++s) {
    const double r = radii_[s];
    const double disc = r * r - closest2;  // = b^2 - c, without cancellation
    if (disc < 0.0) continue;
    const double root = std::sqrt(disc);
    const double t = -b + root;  // the outward crossing comes second
    const bool out = t >= 0.0 && t < double(length);
    if (out) {
      add(s, o + t * d, 1.0, 0);
      ++updates_;
    }
    if (!fluence_) continue;
    // Fluence: both crossings, each by 1 / |mu|, |mu| = root / r (the same at both).
    const double mu = root / r, inv_mu = mu < 0.1 ? 1.0 / 0.05 : 1.0 / mu;
    auto transmittance = [&](double at) { return medium != nullptr ? glm::dvec3(medium->at(float(at))) : glm::dvec3(1.0); };
    if (out) add(s, o + t * d, inv_mu, 1, transmittance(t));
    const double t_in = -b - root;
    if (t_in >= 0.0 && t_in < double(length)) add(s, o + t_in * d, inv_mu, 1, transmittance(t_in));
  }
}

bool ShellDeposit::cells(std::vector<format::Cell>& cells) const {
  const std::vector<double> dual = sphere_->dualAreas();
  const std::size_t count = radii_.size() * vertices_, sets = fluence_ ? 2 : 1;
  cells.resize(count * sets);
  for (std::size_t set = 0; set < sets; ++set)
  for (std::size_t s = 0; s < radii_.size(); ++s) {
    const double rel = double(radii_[s]) / bound_radius_;  // the share was divided by r_b^2
    for (std::size_t v = 0; v < vertices_; ++v) {
      const std::size_t i = s * vertices_ + v;
      const std::int64_t* a = &acc_[stride_ * i + 6 * set];
      const double inv_area = 1.0 / (dual[v] * rel * rel);
      format::Cell& c = cells[set * count + i];
      for (int k = 0; k < 3; ++k) c.rgb[k] = float(fromFixed(a[k]) * inv_area);
      const glm::u16vec2 e = encodeOctahedral(glm::vec3(float(fromFixed(a[3])), float(fromFixed(a[4])), float(fromFixed(a[5]))));
      c.dir[0] = e.x;
      c.dir[1] = e.y;
    }
  }
  return true;
}

}  // namespace caustica
