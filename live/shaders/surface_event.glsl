// GLSL mirror of scatterAtSurface() in baker/include/caustica/baker/surface_event.h: the one
// specular surface event (Beer-Lambert over the segment inside, metal reflection, Snell
// refraction with total internal reflection, Fresnel by mode, the geometric-normal fix-up, the
// next ray's offset). Keep the two equal line for line: Optics.GlslSurfaceEventMatchesTheCpu
// runs both on the same hits (tests/gpu/events.comp).
const uint FRESNEL_OFF = 0u, FRESNEL_SAMPLE = 1u, FRESNEL_TRANSMIT = 2u, FRESNEL_REFLECT = 3u;
const uint EVENT_ENTER = 0u, EVENT_EXIT = 1u, EVENT_REFLECT = 2u, EVENT_METAL = 3u;

struct SurfaceEvent {
  vec3 origin;
  vec3 direction;
  vec3 weight;
  uint kind;
  bool inside;
  bool geometric;  // step 4 redid the event about n_g
};

vec3 reflectDir(vec3 d, vec3 n) { return d - 2.0 * dot(d, n) * n; }

// Snell refraction of unit d about unit n facing the incoming side, eta = n_i / n_t.
bool refractDir(vec3 d, vec3 n, float eta, out vec3 t) {
  float cos_i = -dot(d, n);
  float sin2_t = eta * eta * max(0.0, 1.0 - cos_i * cos_i);
  if (sin2_t >= 1.0) return false;
  float cos_t = sqrt(1.0 - sin2_t);
  t = eta * d + (eta * cos_i - cos_t) * n;
  return true;
}

// Unpolarised Fresnel reflectance (Born & Wolf), cos_i > 0 of incidence, eta = n_i / n_t.
float fresnelDielectric(float cos_i, float eta) {
  cos_i = min(1.0, max(0.0, cos_i));
  float sin2_t = eta * eta * (1.0 - cos_i * cos_i);
  if (sin2_t >= 1.0) return 1.0;
  float cos_t = sqrt(1.0 - sin2_t);
  float rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  float rp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5 * (rs * rs + rp * rp);
}

// `u` in [0, 1) is used in FRESNEL_SAMPLE only.
SurfaceEvent scatterAtSurface(vec3 origin, vec3 dir, float t, vec3 ng, vec3 ns, bool metal, vec3 absorption,
                              vec3 reflectance, float ior, uint mode, float offset, float u) {
  SurfaceEvent e;
  e.weight = vec3(1.0);
  vec3 p = origin + t * dir;
  bool entering = dot(dir, ng) < 0.0;
  // 1. Beer-Lambert over the segment inside the material.
  if (!entering && !metal) e.weight = exp(-absorption * t);
  // 2-3. The event about the shading normal facing the incoming ray.
  vec3 n = entering ? ns : -ns;
  vec3 next;
  bool transmitted = false;
  float kept = 1.0;
  if (metal) {
    next = reflectDir(dir, n);
    e.weight *= reflectance;
  } else {
    float eta = entering ? 1.0 / ior : ior;
    vec3 refracted;
    if (!refractDir(dir, n, eta, refracted)) {
      next = reflectDir(dir, n);
    } else if (mode == FRESNEL_SAMPLE && u < fresnelDielectric(-dot(dir, n), eta)) {
      next = reflectDir(dir, n);
    } else if (mode == FRESNEL_REFLECT) {
      next = reflectDir(dir, n);
      e.weight *= fresnelDielectric(-dot(dir, n), eta);
    } else {
      if (mode == FRESNEL_TRANSMIT) kept = 1.0 - fresnelDielectric(-dot(dir, n), eta);
      next = refracted;
      transmitted = true;
    }
  }
  // 4. Wrong side of the true surface: redo about n_g.
  float want = entering != transmitted ? 1.0 : -1.0;
  e.geometric = dot(next, ng) * want <= 0.0;
  if (e.geometric) {
    vec3 gn = entering ? ng : -ng;
    vec3 refracted;
    if (transmitted && refractDir(dir, gn, entering ? 1.0 / ior : ior, refracted)) {
      next = refracted;
    } else {
      next = reflectDir(dir, gn);
      transmitted = false;
    }
  }
  // 5. The next ray.
  if (transmitted) e.weight *= kept;
  e.direction = normalize(next);
  e.kind = metal ? EVENT_METAL : transmitted ? (entering ? EVENT_ENTER : EVENT_EXIT) : EVENT_REFLECT;
  e.inside = !metal && dot(e.direction, ng) < 0.0;
  e.origin = p + (dot(e.direction, ng) > 0.0 ? offset : -offset) * ng;
  return e;
}
