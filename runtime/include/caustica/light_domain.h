#pragma once
// Light domains (scene key bake.lights.domain): which light directions an asset holds. The
// baker keeps the geodesic samples whose triangles touch the domain; the lookup clamps a light
// direction outside the domain to its edge.
#include <glm/vec3.hpp>

#include "caustica/format/asset.h"

namespace caustica {

[[nodiscard]] bool insideDomain(const format::LightDomain& d, const glm::vec3& L) noexcept;

// The nearest direction of the domain to unit L (L itself when inside): for a cone, L turned
// towards the axis onto the boundary; for a list, the nearest listed direction.
[[nodiscard]] glm::vec3 clampToDomain(const format::LightDomain& d, const glm::vec3& L) noexcept;

// True when the spherical triangle (a, b, c) (unit, counter-clockwise) has a point in the domain.
[[nodiscard]] bool triangleTouchesDomain(const format::LightDomain& d, const glm::vec3& a, const glm::vec3& b,
                                         const glm::vec3& c) noexcept;

}  // namespace caustica
