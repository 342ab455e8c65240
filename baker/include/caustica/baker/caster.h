#pragma once
// The caster as every method traces it: its geometry (caster_geometry.h), material and Embree
// scene (caster_scene.h), built once from the scene's caster description. The baker, the live
// mode, the brute-force reference and the view all trace one of these; none needs a Baker.
#include <memory>

#include "caustica/baker/caster_geometry.h"
#include "caustica/baker/caster_scene.h"
#include "caustica/baker/scene.h"
#include "caustica/baker/surface_event.h"

namespace caustica {

class Caster {
 public:
  // Imports and checks the mesh (or sets up the sphere) and builds the Embree scene. Throws Error.
  explicit Caster(const CasterDesc& desc);
  Caster(CasterGeometry geometry, const MaterialDesc& material);
  Caster(const Caster&) = delete;
  Caster& operator=(const Caster&) = delete;

  [[nodiscard]] const CasterGeometry& geometry() const noexcept { return *geometry_; }
  [[nodiscard]] const MaterialDesc& material() const noexcept { return material_; }
  [[nodiscard]] const CasterScene& scene() const noexcept { return *scene_; }
  // Origin offset off the surface after an event: 1e-5 of the scene's extent (r_b + |O|_inf), so
  // that scenes of 1e-3 m and 1e4 m behave alike.
  [[nodiscard]] float rayOffset() const noexcept { return ray_offset_; }
  // Whether light inside the caster after its first event is caustic light too: a free-form
  // patch with an open interior (water below its surface), never a sphere or a mesh.
  [[nodiscard]] bool openInterior() const noexcept { return geometry_->free_form && geometry_->free_form_desc.open_interior; }

  [[nodiscard]] bool intersect(const glm::vec3& origin, const glm::vec3& dir, SurfaceHit& hit) const {
    return scene_->intersect(origin, dir, hit);
  }
  // The surface event at `hit` with this caster's material (surface_event.h).
  template <class Uniform>
  [[nodiscard]] SurfaceEvent scatter(const glm::vec3& origin, const glm::vec3& dir, const SurfaceHit& hit, int channel,
                                     FresnelMode mode, Uniform&& uniform) const {
    return scatterAtSurface(origin, dir, hit, material_, material_.ior[channel < 3 ? channel : 0], mode, ray_offset_,
                            uniform);
  }

 private:
  std::unique_ptr<CasterGeometry> geometry_;  // owned apart: the Embree scene points into it
  MaterialDesc material_;
  std::unique_ptr<CasterScene> scene_;
  float ray_offset_ = 1e-5f;
};

}  // namespace caustica
