#include "caustica/baker/caster_scene.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include <glm/geometric.hpp>

#include "caustica/baker/error.h"
#include "caustica/baker/free_form.h"

namespace caustica {
namespace {

// Embree's error callback: remember the first error of the device to report it as Error.
void onEmbreeError(void* user, RTCError code, const char* message) {
  auto* first = static_cast<std::string*>(user);
  if (first->empty()) first->assign("Embree error " + std::to_string(int(code)) + ": " + (message ? message : ""));
}

struct SphereData {
  glm::vec3 centre;
  float radius;
};

void sphereBounds(const RTCBoundsFunctionArguments* args) {
  const auto* s = static_cast<const SphereData*>(args->geometryUserPtr);
  RTCBounds* b = args->bounds_o;
  b->lower_x = s->centre.x - s->radius, b->lower_y = s->centre.y - s->radius, b->lower_z = s->centre.z - s->radius;
  b->upper_x = s->centre.x + s->radius, b->upper_y = s->centre.y + s->radius, b->upper_z = s->centre.z + s->radius;
}

// Records a user geometry's hit of ray i of the packet: its distance, unit normal and the u
// coordinate that says what was hit (a free-form clip face: 1).
void recordHit(const RTCIntersectFunctionNArguments* args, RTCRayN* ray, RTCHitN* hit, unsigned i, double t, const glm::dvec3& n, float u) {
  RTCRayN_tfar(ray, args->N, i) = float(t);
  RTCHitN_Ng_x(hit, args->N, i) = float(n.x);
  RTCHitN_Ng_y(hit, args->N, i) = float(n.y);
  RTCHitN_Ng_z(hit, args->N, i) = float(n.z);
  RTCHitN_u(hit, args->N, i) = u;
  RTCHitN_v(hit, args->N, i) = 0.0f;
  RTCHitN_primID(hit, args->N, i) = args->primID;
  RTCHitN_geomID(hit, args->N, i) = args->geomID;
  RTCHitN_instID(hit, args->N, i, 0) = args->context->instID[0];
}

// Exact ray-sphere intersection, both roots, in double precision relative to the centre
// (stable for rays that start on the surface).
void sphereIntersect(const RTCIntersectFunctionNArguments* args) {
  const auto* s = static_cast<const SphereData*>(args->geometryUserPtr);
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const glm::dvec3 o(RTCRayN_org_x(ray, args->N, i) - s->centre.x, RTCRayN_org_y(ray, args->N, i) - s->centre.y,
                       RTCRayN_org_z(ray, args->N, i) - s->centre.z);
    const glm::dvec3 d(RTCRayN_dir_x(ray, args->N, i), RTCRayN_dir_y(ray, args->N, i), RTCRayN_dir_z(ray, args->N, i));
    const double a = glm::dot(d, d), b = glm::dot(o, d), r = s->radius;
    const double c = glm::dot(o, o) - r * r;
    // Discriminant in the form b^2 - a c = a (r^2 - |o x d|^2 / a): no cancellation for far rays.
    const glm::dvec3 oxd = glm::cross(o, d);
    const double disc = a * (r * r) - glm::dot(oxd, oxd);
    if (disc < 0) continue;
    const double sq = std::sqrt(disc);
    const double q = b > 0 ? -(b + sq) : -(b - sq);  // cancellation-free pair of roots
    double t0 = q / a, t1 = q != 0 ? c / q : t0;
    if (t0 > t1) std::swap(t0, t1);
    const float tnear = RTCRayN_tnear(ray, args->N, i), tfar = RTCRayN_tfar(ray, args->N, i);
    double t = t0 > tnear ? t0 : t1;
    if (!(t > tnear) || !(t < tfar)) continue;
    recordHit(args, ray, hit, i, t, (o + t * d) / r, 0.0f);
  }
}

void sphereOccluded(const RTCOccludedFunctionNArguments* args) {
  (void)args;  // the baker never asks occlusion queries
}

// A free-form patch (free_form.h): its box as the bounds, its exact intersector in double. A
// clip face is marked by u = 1.
void freeFormBounds(const RTCBoundsFunctionArguments* args) {
  const auto* s = static_cast<const FreeFormSurface*>(args->geometryUserPtr);
  RTCBounds* b = args->bounds_o;
  b->lower_x = s->boundsMin().x, b->lower_y = s->boundsMin().y, b->lower_z = s->boundsMin().z;
  b->upper_x = s->boundsMax().x, b->upper_y = s->boundsMax().y, b->upper_z = s->boundsMax().z;
}

void freeFormIntersect(const RTCIntersectFunctionNArguments* args) {
  const auto* s = static_cast<const FreeFormSurface*>(args->geometryUserPtr);
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const glm::dvec3 o(RTCRayN_org_x(ray, args->N, i), RTCRayN_org_y(ray, args->N, i), RTCRayN_org_z(ray, args->N, i));
    const glm::dvec3 d(RTCRayN_dir_x(ray, args->N, i), RTCRayN_dir_y(ray, args->N, i), RTCRayN_dir_z(ray, args->N, i));
    FreeFormHit h;
    if (!s->intersect(o, d, double(RTCRayN_tnear(ray, args->N, i)), double(RTCRayN_tfar(ray, args->N, i)), h)) continue;
    recordHit(args, ray, hit, i, h.t, h.normal, h.clip_face ? 1.0f : 0.0f);
  }
}

}  // namespace

struct CasterScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::string first_error;
  SphereData sphere{};
  bool analytic = false;
  std::unique_ptr<FreeFormSurface> free_form;
  const TriangleMesh* mesh = nullptr;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

CasterScene::CasterScene(const CasterGeometry& geometry) : geometry_(geometry), impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.device = rtcNewDevice(nullptr);
  if (I.device == nullptr) throw Error("Embree: cannot create a device");
  rtcSetDeviceErrorFunction(I.device, onEmbreeError, &I.first_error);
  I.scene = rtcNewScene(I.device);
  rtcSetSceneBuildQuality(I.scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(I.scene, RTC_SCENE_FLAG_ROBUST);

  RTCGeometry geom;
  if (geometry.free_form) {
    I.analytic = true;
    I.free_form = std::make_unique<FreeFormSurface>(geometry.free_form_desc);
    geom = rtcNewGeometry(I.device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, 1);
    rtcSetGeometryUserData(geom, I.free_form.get());
    rtcSetGeometryBoundsFunction(geom, freeFormBounds, nullptr);
    rtcSetGeometryIntersectFunction(geom, freeFormIntersect);
    rtcSetGeometryOccludedFunction(geom, sphereOccluded);
  } else if (geometry.analytic_sphere) {
    I.analytic = true;
    I.sphere = SphereData{geometry.sphere_centre, geometry.sphere_radius};
    geom = rtcNewGeometry(I.device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, 1);
    rtcSetGeometryUserData(geom, &I.sphere);
    rtcSetGeometryBoundsFunction(geom, sphereBounds, nullptr);
    rtcSetGeometryIntersectFunction(geom, sphereIntersect);
    rtcSetGeometryOccludedFunction(geom, sphereOccluded);
  } else {
    const TriangleMesh& m = geometry.mesh;
    I.mesh = &m;
    geom = rtcNewGeometry(I.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Shared buffers: Embree reads the mesh in place (it needs 16 bytes of padding at the end of
    // the vertex buffer, so vertices are copied into an Embree-owned buffer instead).
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), m.positions.size()));
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), m.triangles.size()));
    if (v == nullptr || t == nullptr) throw Error(I.first_error.empty() ? "Embree: out of memory" : I.first_error);
    for (std::size_t i = 0; i < m.positions.size(); ++i)
      v[3 * i] = m.positions[i].x, v[3 * i + 1] = m.positions[i].y, v[3 * i + 2] = m.positions[i].z;
    for (std::size_t i = 0; i < m.triangles.size(); ++i)
      t[3 * i] = m.triangles[i].x, t[3 * i + 1] = m.triangles[i].y, t[3 * i + 2] = m.triangles[i].z;
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(I.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(I.scene);
  if (!I.first_error.empty()) throw Error(I.first_error);
}

CasterScene::~CasterScene() = default;

bool CasterScene::intersect(const glm::vec3& origin, const glm::vec3& direction, SurfaceHit& out) const {
  const Impl& I = *impl_;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = origin.x, rh.ray.org_y = origin.y, rh.ray.org_z = origin.z;
  rh.ray.dir_x = direction.x, rh.ray.dir_y = direction.y, rh.ray.dir_z = direction.z;
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.time = 0.0f;
  rh.ray.mask = ~0u;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(I.scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

  out.t = rh.ray.tfar;
  if (I.analytic) {
    out.geometric_normal = glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);  // already unit
    out.shading_normal = out.geometric_normal;
    out.passthrough = rh.hit.u == 1.0f;  // a free-form clip face
    out.patch = out.passthrough ? 1u : 0u;
    return true;
  }
  // The geometric normal from the winding, (p1 - p0) x (p2 - p0): outwards for an oriented mesh.
  const glm::uvec3 tri = I.mesh->triangles[rh.hit.primID];
  const std::vector<glm::vec3>& P = I.mesh->positions;
  const glm::vec3 ng = glm::normalize(glm::cross(P[tri.y] - P[tri.x], P[tri.z] - P[tri.x]));
  const float u = rh.hit.u, v = rh.hit.v;
  glm::vec3 ns = (1.0f - u - v) * I.mesh->normals[tri.x] + u * I.mesh->normals[tri.y] + v * I.mesh->normals[tri.z];
  const float len = glm::length(ns);
  ns = len > 1e-12f ? ns / len : ng;
  if (glm::dot(ns, ng) < 0.0f) ns = -ns;  // shading normal on the geometric side
  out.geometric_normal = ng;
  out.shading_normal = ns;
  out.patch = I.mesh->patch[rh.hit.primID];
  out.triangle = rh.hit.primID;
  return true;
}

std::uint64_t CasterScene::intersectRaw(const std::vector<RayRecord>& rays, int threads) const {
  const RTCScene scene = impl_->scene;
  tbb::task_arena arena(threads);
  return arena.execute([&] {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, rays.size(), 4096), std::uint64_t(0),
        [&](const tbb::blocked_range<std::size_t>& r, std::uint64_t hits) {
          RTCIntersectContext context;
          rtcInitIntersectContext(&context);
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            RTCRayHit rh;
            rh.ray.org_x = rays[i].origin.x, rh.ray.org_y = rays[i].origin.y, rh.ray.org_z = rays[i].origin.z;
            rh.ray.dir_x = rays[i].direction.x, rh.ray.dir_y = rays[i].direction.y, rh.ray.dir_z = rays[i].direction.z;
            rh.ray.tnear = 0.0f;
            rh.ray.tfar = std::numeric_limits<float>::infinity();
            rh.ray.time = 0.0f;
            rh.ray.mask = ~0u;
            rh.ray.id = 0;
            rh.ray.flags = 0;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &context, &rh);
            hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
          }
          return hits;
        },
        [](std::uint64_t a, std::uint64_t b) { return a + b; });
  });
}

}  // namespace caustica
