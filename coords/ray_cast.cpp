#include "coords/ray_cast.h"

#include "core/errors.h"

#include <embree3/rtcore.h>
#include <limits>
#include <string>

namespace ecgtwin::coords {

struct SurfaceScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  Points V;
  Tris F;
  Eigen::Vector3d lo, hi;
};

namespace {

void check(RTCDevice d, const char* what) {
  const RTCError e = rtcGetDeviceError(d);
  if (e != RTC_ERROR_NONE)
    throw AlgorithmError(std::string("Embree: ") + what + " failed (error " + std::to_string(int(e)) + ")");
}

// Ray parameter at which the line origin + t·dir meets the plane of triangle f (double).
double plane_t(const Points& V, const Tris& F, int f, const Eigen::Vector3d& o,
               const Eigen::Vector3d& d) {
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  const Eigen::Vector3d n = (b - a).cross(c - a);
  return n.dot(a - o) / n.dot(d);
}

} // namespace

SurfaceScene::SurfaceScene(const Points& V, const Tris& F) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.V = V;
  m.F = F;
  m.lo = V.colwise().minCoeff().transpose();
  m.hi = V.colwise().maxCoeff().transpose();
  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw AlgorithmError("Embree: cannot create a device");
  m.scene = rtcNewScene(m.device);
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
      RTC_FORMAT_FLOAT3, 3 * sizeof(float), size_t(V.rows())));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0,
      RTC_FORMAT_UINT3, 3 * sizeof(unsigned), size_t(F.rows())));
  check(m.device, "allocating buffers");
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = float(V(i, k));
  for (Eigen::Index i = 0; i < F.rows(); ++i)
    for (int k = 0; k < 3; ++k) ib[3 * i + k] = unsigned(F(i, k));
  rtcCommitGeometry(g);
  rtcAttachGeometry(m.scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(m.scene);
  check(m.device, "building the BVH");
}

SurfaceScene::~SurfaceScene() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

std::optional<RayHit> SurfaceScene::outermost(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  const Impl& m = *impl_;
  // Start beyond the bounding box, on the ray, and look back to the origin: the first hit
  // is the outermost one.
  const double reach = ((m.hi - m.lo).norm() + (o - 0.5 * (m.lo + m.hi)).norm()) / d.norm() * 1.01 + 1;
  const Eigen::Vector3d far = o + reach * d;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = float(far.x());
  rh.ray.org_y = float(far.y());
  rh.ray.org_z = float(far.z());
  rh.ray.dir_x = float(-d.x());
  rh.ray.dir_y = float(-d.y());
  rh.ray.dir_z = float(-d.z());
  rh.ray.tnear = 0.f;
  rh.ray.tfar = float(reach);
  rh.ray.mask = 0xffffffffu;
  rh.ray.flags = 0;
  rh.ray.time = 0.f;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(m.scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  RayHit hit;
  hit.triangle = int(rh.hit.primID);
  hit.t = plane_t(m.V, m.F, hit.triangle, o, d);
  if (!std::isfinite(hit.t)) hit.t = reach - double(rh.ray.tfar);
  if (hit.t < 0) {
    // The float query accepted a hit a rounding error behind the origin.
    if (hit.t < -1e-6 * reach) return std::nullopt;
    hit.t = 0;
  }
  hit.point = o + hit.t * d;
  return hit;
}

std::optional<RayHit> outermost_brute_force(const Points& V, const Tris& F,
                                            const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  std::optional<RayHit> best;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
    const double det = e1.dot(p);
    if (det == 0) continue;
    const Eigen::Vector3d s = o - a;
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(q) / det;
    if (t < 0) continue;
    if (!best || t > best->t) best = RayHit{int(f), t, o + t * d};
  }
  return best;
}

} // namespace ecgtwin::coords
