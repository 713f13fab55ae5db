// The long axis of a real heart and of shapes made from it, against a known axis.
// The Cobiveco geo1 surface (read from $ECGTWIN_GEO1, else $ECGTWIN_SHARED/data/meshes/
// cobiveco-geo1/heart.vtp; skipped with a message when absent) is placed like `anatomy
// --heart-surface` places it, and mapped by: the identity, a uniform dilation to 1.7x its
// volume, x1.3 along its base normal (elongated), x1.3 across it (broadened), and a squeeze
// of the strip of base between the LV and RV openings to 40 % of its width (septal strip).
// Each shape is put in three random rigid frames and sampled on a block there
// (tests/axes/sampled_heart.h; 2.5 mm cells, 3.5 mm in the third), so each frame is its
// own stair-stepped mesh. The known long axis is
// geo1's base-plane normal carried by the map: for an affine map x -> A x, normals go by
// A^-T; the strip squeeze moves points within the base plane only, so the plane fitted to
// its mapped base points gives it. Verification: AB within 5 degrees of the known axis on
// every heart and frame, the LV->RV check passes, and RL points from the LV towards the RV.
// Prints the table of every candidate's angle to the known axis.
#include "sampled_heart.h"

#include "anatomy/heart_surface.h"
#include "geometry/axes.h"
#include "io/read_mesh.h"
#include "geometry/tag_table.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <random>

using namespace ecgtwin;
using Vec = Eigen::Vector3d;

namespace {

std::string geo1_path() {
  if (const char* p = std::getenv("ECGTWIN_GEO1"); p && *p) return p;
  const char* shared = std::getenv("ECGTWIN_SHARED");
  const std::string root = shared && *shared ? shared : ECGTWIN_SHARED_DEFAULT;
  return root + "/data/meshes/cobiveco-geo1/heart.vtp";
}

double angle_deg(const Vec& u, const Vec& v) { return std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / M_PI; }

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

// Unit normal of the least-squares plane of `pts`, oriented towards `towards`.
Vec plane_normal(const std::vector<Vec>& pts, const Vec& towards) {
  Vec c = Vec::Zero();
  for (const Vec& x : pts) c += x / double(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec& x : pts) cov += (x - c) * (x - c).transpose();
  Vec n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  return (towards - c).dot(n) < 0 ? Vec(-n) : n;
}

// geo1 as placed in the sample torso, with its frame: u = base normal towards the apex,
// p = LV -> RV (endocardial point centroids) across u, q = u x p.
struct Geo1 {
  anatomy::PlacedHeart heart;
  std::vector<Vec> base, lv_rim, rv_rim; // placed points of the base, and of each cavity's rim
  Vec centroid, base_centre, u, p, q;
};

Geo1 load_geo1(const std::string& path) {
  Geo1 g;
  g.heart = anatomy::place_heart_surface(path, anatomy::TorsoDims{});
  const SurfaceMesh s = read_surface(path);
  const Eigen::MatrixXd& cls = s.point_data.at("class");
  const std::vector<Vec>& x = g.heart.points;
  std::vector<char> on_lv(x.size(), 0), on_rv(x.size(), 0);
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    int c = 0;
    for (int k = 0; k < 3; ++k) c = std::max(c, int(std::lround(cls(s.F(f, k), 0))));
    for (int k = 0; k < 3 && (c == 3 || c == 4); ++k) (c == 3 ? on_lv : on_rv)[size_t(s.F(f, k))] = 1;
  }
  Vec lv = Vec::Zero(), rv = Vec::Zero(), all = Vec::Zero();
  int nl = 0, nr = 0;
  for (size_t v = 0; v < x.size(); ++v) {
    const int c = int(std::lround(cls(Eigen::Index(v), 0)));
    all += x[v] / double(x.size());
    if (c == 1) g.base.push_back(x[v]);
    if (c == 1 && on_lv[v]) g.lv_rim.push_back(x[v]);
    if (c == 1 && on_rv[v]) g.rv_rim.push_back(x[v]);
    if (c == 3) lv += x[v], ++nl;
    if (c == 4) rv += x[v], ++nr;
  }
  g.centroid = all;
  g.base_centre = Vec::Zero();
  for (const Vec& b : g.base) g.base_centre += b / double(g.base.size());
  g.u = plane_normal(g.base, g.centroid);
  const Vec d = rv / nr - lv / nl;
  g.p = (d - d.dot(g.u) * g.u).normalized();
  g.q = g.u.cross(g.p);
  return g;
}

// A shape made from geo1 (placed frame): its map, the inverse (to sample it) and the known
// long axis.
struct Shape {
  std::string name;
  std::function<Vec(const Vec&)> forward, inverse;
  Vec known;
};

Shape affine(const std::string& name, const Geo1& g, const Vec& centre, double fu, double fp, double fq) {
  const Eigen::Matrix3d A =
      fu * g.u * g.u.transpose() + fp * g.p * g.p.transpose() + fq * g.q * g.q.transpose();
  const Eigen::Matrix3d Ai = A.inverse();
  Shape s{name, [=](const Vec& x) { return Vec(centre + A * (x - centre)); },
          [=](const Vec& y) { return Vec(centre + Ai * (y - centre)); }, Vec::Zero()};
  s.known = (Ai.transpose() * g.u).normalized();
  return s;
}

// The strip of base between the two openings squeezed along p by x_p' = x_p (1 - a w),
// w = exp(-(x_u/15)^2 - (x_q/25)^2) about the strip's centre (base points within 6 mm of
// both rims): the Jacobian 1 - a w > 0 keeps the surface embedded; u and q are unchanged,
// so the inverse is x_p = x_p' / (1 - a w).
Shape septal_strip(const Geo1& g) {
  Vec c = Vec::Zero();
  int n = 0;
  auto near = [](const Vec& x, const std::vector<Vec>& rim) {
    for (const Vec& r : rim)
      if ((x - r).norm() < 6) return true;
    return false;
  };
  for (const Vec& b : g.base)
    if (near(b, g.lv_rim) && near(b, g.rv_rim)) c += b, ++n;
  c /= std::max(n, 1);
  const double a = 0.6;
  const Vec u = g.u, p = g.p, q = g.q;
  auto w = [=](const Vec& x) { return std::exp(-std::pow((x - c).dot(u) / 15, 2) - std::pow((x - c).dot(q) / 25, 2)); };
  Shape s{"septal_strip", [=](const Vec& x) { return Vec(x - a * w(x) * (x - c).dot(p) * p); },
          [=](const Vec& y) { return Vec(y + (1 / (1 - a * w(y)) - 1) * (y - c).dot(p) * p); }, Vec::Zero()};
  std::vector<Vec> moved;
  for (const Vec& b : g.base) moved.push_back(s.forward(b));
  s.known = plane_normal(moved, s.forward(g.centroid));
  return s;
}

std::vector<Shape> shapes(const Geo1& g) {
  const double k = std::cbrt(1.7);
  return {affine("geo1", g, g.centroid, 1, 1, 1), affine("dilated", g, g.centroid, k, k, k),
          affine("elongated", g, g.base_centre, 1.3, 1, 1), affine("broadened", g, g.base_centre, 1, 1.3, 1.3),
          septal_strip(g)};
}

// The shape in the frame y = R x + t, sampled on a block of `cell` mm cubes.
TetMesh sample(const Geo1& g, const Shape& s, const Eigen::Matrix3d& R, const Vec& t, double cell) {
  Vec lo = Vec::Constant(1e300), hi = -lo;
  for (int c = 0; c < 8; ++c) {
    const Vec x((c & 1) ? g.heart.hi.x() : g.heart.lo.x(), (c & 2) ? g.heart.hi.y() : g.heart.lo.y(),
                (c & 4) ? g.heart.hi.z() : g.heart.lo.z());
    // An affine map keeps the shape inside the hull of the mapped corners; the strip
    // squeeze moves points towards a plane through a base point, inside the placed box.
    for (const Vec& y : {Vec(R * s.forward(x) + t), Vec(R * x + t)}) {
      lo = lo.cwiseMin(y);
      hi = hi.cwiseMax(y);
    }
  }
  const Vec pad = Vec::Constant(2 * cell);
  return test::sample_labelled_region(lo - pad, hi + pad, cell, [&](const Vec& y) {
    return anatomy::heart_surface_label(g.heart, s.inverse(R.transpose() * (y - t)));
  });
}

const AxisCandidate& find(const CardiacAxes& a, const std::string& name) {
  for (const auto& c : a.candidates)
    if (c.name == name) return c;
  throw std::runtime_error("no candidate " + name);
}

} // namespace

TEST(Geo1LongAxis, TestHeartsInRandomFramesWithinFiveDegrees) {
  const std::string path = geo1_path();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "geo1 surface absent: " << path << " (set ECGTWIN_GEO1)";
  const Geo1 g = load_geo1(path);
  std::mt19937 rng(2103);
  std::uniform_real_distribution<double> shift(-60, 60);
  std::printf("heart        frame cell tets    chosen      | angle to the known long axis (deg): pca base_normal "
              "lv_cavity apex_base | AB    RL\n");
  for (const Shape& s : shapes(g))
    for (int frame = 0; frame < 3; ++frame) {
      const Eigen::Matrix3d R = random_rotation(rng);
      const Vec t(shift(rng), shift(rng), shift(rng));
      // Frame 2 on 3.5 mm cells, coarser than most of geo1's wall (median 3.1 mm thick).
      const double cell = frame < 2 ? 2.5 : 3.5;
      const TetMesh m = sample(g, s, R, t, cell);
      const Vec known = R * s.known;
      CardiacAxes a;
      ASSERT_NO_THROW(a = compute_axes(m, default_tag_table())) << s.name << " frame " << frame;
      // RL: from the LV towards the RV, i.e. along the mapped p across the known axis.
      Vec p = R * (s.forward(g.base_centre + g.p) - s.forward(g.base_centre));
      p = (p - p.dot(known) * known).normalized();
      std::printf("%-12s %d %.1f %8ld %-11s |", s.name.c_str(), frame, cell, long(m.T.rows()), a.long_axis.c_str());
      for (const char* n : {"pca", "base_normal", "lv_cavity", "apex_base"})
        std::printf(" %6.2f", find(a, n).valid ? angle_deg(find(a, n).axis, known) : -1.0);
      std::printf(" | %5.2f %5.1f\n", angle_deg(a.ab, known), angle_deg(a.rl, p));
      EXPECT_LE(angle_deg(a.ab, known), 5.0) << s.name << " frame " << frame << ": " << a.long_axis_rule;
      EXPECT_LT(angle_deg(a.rl, p), 30.0) << s.name << " frame " << frame;
    }
}

TEST(Geo1LongAxis, StudyDefinitionIsTheBroadAxisOfGeo1) {
  // The study's definition stays reproducible (--long-axis pca), and on geo1 it is the
  // broad axis: far from the base normal, which is why auto leaves it.
  const std::string path = geo1_path();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "geo1 surface absent: " << path << " (set ECGTWIN_GEO1)";
  const Geo1 g = load_geo1(path);
  const Shape s = shapes(g)[0];
  const TetMesh m = sample(g, s, Eigen::Matrix3d::Identity(), Vec::Zero(), 2.5);
  AxesOptions forced;
  forced.long_axis = "pca";
  const CardiacAxes a = compute_axes(m, default_tag_table(), forced);
  EXPECT_EQ(a.long_axis, "pca");
  EXPECT_GT(angle_deg(a.ab, s.known), 45.0);
  const CardiacAxes b = compute_axes(m, default_tag_table());
  EXPECT_EQ(b.long_axis, "base_normal") << b.long_axis_rule;
  EXPECT_LE(angle_deg(b.ab, s.known), 5.0);
}
