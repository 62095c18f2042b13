// Ray casting against a triangle mesh with Embree 3, refined in double precision.
//
// Decision (the issue asked to choose between Embree, VTK's locators or our own BVH by benchmark;
// bench/ray_caster.cpp, one core, ~82k-triangle lumpy icosphere + box, random rays):
// - Our own binned-SAH BVH (two-child float nodes, SSE2 slab test, double Moller-Trumbore):
//   1.25-1.5M rays/s, below the >= 2M rays/s budget even after tuning.
// - Embree 3.13 rtcIntersect1: 4.5-5.0M rays/s on the same rays. Chosen.
// - vtkOBBTree / vtkCellLocator: single-ray queries, several times slower than a flattened BVH, and
//   they would pull VTK into core/sim (VTK stays in the widgets, DESIGN.md). Not measured further.
// Embree is single precision, so every hit is refined: t is recomputed in double with Moller-Trumbore
// on the hit triangle of the double mesh (the same formula cast_brute_force uses, so a hit on the
// same triangle gives the same t), and the normal is that triangle's double geometric normal. The
// scene is built with RTC_SCENE_FLAG_ROBUST (watertight intersection): a ray through an edge or a
// vertex shared by triangles hits one of them. Embree is queried over a slightly widened interval and
// the refined t decides (t_min, t_max], so the interval ends are exact in double.
// Embree headers stay in this file; core/sim links embree privately.

#include "core/sim/ray_caster.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace haptoscope::sim {

namespace {

struct Vec {
  double x, y, z;
};

inline Vec sub(const Vec& a, const Vec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec cross(const Vec& a, const Vec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double dot(const Vec& a, const Vec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec to_vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Triangle as vertex 0 and its two edges, computed the same way for the caster and the brute force.
struct Tri {
  Vec v0, e1, e2;
};

inline Tri make_tri(const Mesh& mesh, std::size_t index) {
  const Eigen::Vector3i& f = mesh.triangles[index];
  const Vec a = to_vec(mesh.vertices[static_cast<std::size_t>(f[0])]);
  const Vec b = to_vec(mesh.vertices[static_cast<std::size_t>(f[1])]);
  const Vec c = to_vec(mesh.vertices[static_cast<std::size_t>(f[2])]);
  return {a, sub(b, a), sub(c, a)};
}

// Barycentric slack of the reference: a ray exactly through an edge shared by two triangles (u or v
// or u + v landing a rounding error outside [0, 1]) still hits at least one of them.
constexpr double kBarycentricEps = 1e-12;

// Moller-Trumbore, both faces, closed triangle widened by kBarycentricEps; true with t when the ray
// hits inside (t_min, t_max].
inline bool intersect(const Tri& tri, const Vec& o, const Vec& d, double t_min, double t_max, double& t) {
  const Vec p = cross(d, tri.e2);
  const double det = dot(tri.e1, p);
  if (det == 0.0) return false;
  const double inv = 1.0 / det;
  const Vec s = sub(o, tri.v0);
  const double u = dot(s, p) * inv;
  if (!(u >= -kBarycentricEps && u <= 1.0 + kBarycentricEps)) return false;
  const Vec q = cross(s, tri.e1);
  const double v = dot(d, q) * inv;
  if (!(v >= -kBarycentricEps && u + v <= 1.0 + kBarycentricEps)) return false;
  const double tt = dot(tri.e2, q) * inv;
  if (!(tt > t_min && tt <= t_max)) return false;
  t = tt;
  return true;
}

// Distance to the triangle's plane along the ray (Moller-Trumbore's t without the inside test);
// NaN when the ray is parallel to the plane.
inline double plane_t(const Tri& tri, const Vec& o, const Vec& d) {
  const Vec p = cross(d, tri.e2);
  const double det = dot(tri.e1, p);
  if (det == 0.0) return NAN;
  const double inv = 1.0 / det;  // as intersect() computes it, so both give the same t
  const Vec q = cross(sub(o, tri.v0), tri.e1);
  return dot(tri.e2, q) * inv;
}

RayHit make_hit(const Tri& tri, int triangle, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                double t) {
  RayHit hit;
  hit.t = t;
  hit.triangle = triangle;
  hit.point = origin + t * direction;
  const Vec n = cross(tri.e1, tri.e2);
  hit.normal = Eigen::Vector3d(n.x, n.y, n.z).normalized();
  return hit;
}

void embree_error(void* /*user*/, RTCError code, const char* message) {
  std::fprintf(stderr, "haptoscope: Embree error %d: %s\n", static_cast<int>(code),
               message != nullptr ? message : "(no message)");
  std::abort();
}

// One device for the process, created on first use (thread-safe static initialisation).
RTCDevice shared_device() {
  struct Holder {
    RTCDevice handle = nullptr;
    Holder() {
      handle = rtcNewDevice(nullptr);
      if (handle == nullptr) {
        std::fprintf(stderr, "haptoscope: cannot create the Embree device (error %d)\n",
                     static_cast<int>(rtcGetDeviceError(nullptr)));
        std::abort();
      }
      rtcSetDeviceErrorFunction(handle, embree_error, nullptr);
    }
    ~Holder() { rtcReleaseDevice(handle); }  // scenes still alive hold their own reference
    Holder(const Holder&) = delete;
    Holder& operator=(const Holder&) = delete;
  };
  static const Holder holder;
  return holder.handle;
}

inline float to_float_down(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -INFINITY);
  return f;
}
inline float to_float_up(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, INFINITY);
  return f;
}

// Embree-side queries are made over [t_min - margin, t_max + margin] and the double refinement decides.
// The margin bounds the single-precision error of Embree's t: rounding of the origin, the vertices
// and the direction (a few float ulps of each), with a generous factor.
constexpr double kMarginUlps = 16.0 * FLT_EPSILON;

}  // namespace

struct RayCaster::Impl {
  Mesh mesh;
  RTCScene scene = nullptr;  // null when the mesh has no usable triangle
  std::vector<Tri> tris;     // per Embree primitive, double precision
  std::vector<int> ids;      // mesh triangle index of each Embree primitive
  double extent = 0.0;       // largest absolute vertex coordinate

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
  }

  [[nodiscard]] double margin(const Eigen::Vector3d& origin, double t) const {
    return kMarginUlps * (origin.cwiseAbs().maxCoeff() + extent + std::abs(t));
  }

  // Closest hit in (t_min, t_max] by the refined t: primitive index and t, or -1.
  int closest(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min, double t_max,
              double& t_out) const {
    if (scene == nullptr || !(t_max > t_min)) return -1;
    const Vec o = to_vec(origin), d = to_vec(direction);
    const float tfar = std::isinf(t_max) ? INFINITY : to_float_up(t_max + margin(origin, t_max));
    float tnear = std::max(0.0f, to_float_down(t_min - margin(origin, t_min)));
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    // Hits just below t_min in double (within the margin) are stepped over one at a time; a fan of
    // triangles meeting at the ray origin gives a few, the bound only guards against a pathology.
    for (int attempt = 0; attempt < 64; ++attempt) {
      RTCRayHit rh{};
      rh.ray.org_x = static_cast<float>(origin.x());
      rh.ray.org_y = static_cast<float>(origin.y());
      rh.ray.org_z = static_cast<float>(origin.z());
      rh.ray.dir_x = static_cast<float>(direction.x());
      rh.ray.dir_y = static_cast<float>(direction.y());
      rh.ray.dir_z = static_cast<float>(direction.z());
      rh.ray.tnear = tnear;
      rh.ray.tfar = tfar;
      rh.ray.mask = ~0u;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &context, &rh);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return -1;
      const auto prim = static_cast<int>(rh.hit.primID);
      const double t_embree = rh.ray.tfar;
      double t = plane_t(tris[static_cast<std::size_t>(prim)], o, d);
      if (!std::isfinite(t)) t = t_embree;  // parallel in double: the refinement failed, keep Embree's t
      if (t > t_max) return -1;             // the closest hit lies beyond the interval
      if (t > t_min) {
        t_out = t;
        return prim;
      }
      tnear = std::nextafter(rh.ray.tfar, INFINITY);
      if (!(tnear <= tfar)) return -1;
    }
    return -1;
  }

  [[nodiscard]] bool any(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, float tnear,
                         float tfar) const {
    if (!(tnear <= tfar)) return false;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray{};
    ray.org_x = static_cast<float>(origin.x());
    ray.org_y = static_cast<float>(origin.y());
    ray.org_z = static_cast<float>(origin.z());
    ray.dir_x = static_cast<float>(direction.x());
    ray.dir_y = static_cast<float>(direction.y());
    ray.dir_z = static_cast<float>(direction.z());
    ray.tnear = tnear;
    ray.tfar = tfar;
    ray.mask = ~0u;
    rtcOccluded1(scene, &context, &ray);
    return ray.tfar == -INFINITY;  // Embree marks an occluded ray this way
  }
};

RayCaster::RayCaster(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  Impl& impl = *impl_;
  impl.mesh = mesh;
  const std::size_t n_vertices = impl.mesh.vertices.size();
  for (const Eigen::Vector3d& v : impl.mesh.vertices) {
    if (v.allFinite()) impl.extent = std::max(impl.extent, v.cwiseAbs().maxCoeff());
  }
  // Usable triangles: indices in range, finite vertices, non-zero area in double. The others can
  // never be hit (the brute force skips them too: det == 0 or NaN).
  for (std::size_t i = 0; i < impl.mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& f = impl.mesh.triangles[i];
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      ok = ok && f[k] >= 0 && static_cast<std::size_t>(f[k]) < n_vertices &&
           impl.mesh.vertices[static_cast<std::size_t>(f[k])].allFinite();
    }
    if (!ok) continue;
    const Tri tri = make_tri(impl.mesh, i);
    const Vec nrm = cross(tri.e1, tri.e2);
    if (nrm.x == 0.0 && nrm.y == 0.0 && nrm.z == 0.0) continue;
    impl.tris.push_back(tri);
    impl.ids.push_back(static_cast<int>(i));
  }
  if (impl.ids.empty()) return;

  const RTCDevice dev = shared_device();
  RTCGeometry geom = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), n_vertices));
  for (std::size_t i = 0; i < n_vertices; ++i) {
    const Eigen::Vector3d& p = impl.mesh.vertices[i];
    for (int k = 0; k < 3; ++k) {
      v[3 * i + static_cast<std::size_t>(k)] = p.allFinite() ? static_cast<float>(p[k]) : 0.0f;
    }
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), impl.ids.size()));
  for (std::size_t i = 0; i < impl.ids.size(); ++i) {
    const Eigen::Vector3i& f = impl.mesh.triangles[static_cast<std::size_t>(impl.ids[i])];
    for (int k = 0; k < 3; ++k) idx[3 * i + static_cast<std::size_t>(k)] = static_cast<unsigned>(f[k]);
  }
  rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geom);
  impl.scene = rtcNewScene(dev);
  rtcSetSceneFlags(impl.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl.scene, RTC_BUILD_QUALITY_HIGH);
  rtcAttachGeometry(impl.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl.scene);
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

std::optional<RayHit> RayCaster::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                      double t_max, double t_min) const {
  double t = 0.0;
  const int prim = impl_->closest(origin, direction, t_min, t_max, t);
  if (prim < 0) return std::nullopt;
  return make_hit(impl_->tris[static_cast<std::size_t>(prim)], impl_->ids[static_cast<std::size_t>(prim)],
                  origin, direction, t);
}

bool RayCaster::occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                         double t_min) const {
  const Impl& impl = *impl_;
  if (impl.scene == nullptr || !(t_max > t_min)) return false;
  // Embree's float t is trusted except within the margin of either end: a hit well inside the
  // interval answers at once; otherwise the two thin slivers at the ends (cheap to traverse) are
  // checked, and only a hit there needs the refined closest hit, as cast() computes it.
  const bool infinite = std::isinf(t_max);
  const float wide_near = std::max(0.0f, to_float_down(t_min - impl.margin(origin, t_min)));
  const float narrow_near = to_float_up(t_min + impl.margin(origin, t_min));
  const float narrow_far = infinite ? INFINITY : to_float_down(t_max - impl.margin(origin, t_max));
  const float wide_far = infinite ? INFINITY : to_float_up(t_max + impl.margin(origin, t_max));
  if (impl.any(origin, direction, narrow_near, narrow_far)) return true;
  if (!impl.any(origin, direction, wide_near, narrow_near) &&
      (infinite || !impl.any(origin, direction, narrow_far, wide_far))) {
    return false;
  }
  double t = 0.0;
  return impl.closest(origin, direction, t_min, t_max, t) >= 0;
}

const Mesh& RayCaster::mesh() const { return impl_->mesh; }

std::optional<RayHit> cast_brute_force(const Mesh& mesh, const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& direction, double t_max, double t_min) {
  const Vec o = to_vec(origin), d = to_vec(direction);
  int best = -1;
  double best_t = t_max;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    double t;
    if (intersect(make_tri(mesh, i), o, d, t_min, best_t, t)) {
      best_t = t;
      best = static_cast<int>(i);
    }
  }
  if (best < 0) return std::nullopt;
  return make_hit(make_tri(mesh, static_cast<std::size_t>(best)), best, origin, direction, best_t);
}

}  // namespace haptoscope::sim
