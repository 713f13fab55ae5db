// Remesh library tests: the bounded runner, the carve cleaning, the Gmsh fill and the
// whole halo + remesh chain on a synthetic heart-in-box model (exact conformity by ids).
#include "core/atomic_file.h"
#include "geometry/boundary.h"
#include "core/errors.h"
#include "io/read_mesh.h"
#include "geometry/mesh_quality.h"
#include "model_fixture.h"
#include "remesh/boundary_check.h"
#include "remesh/bounded.h"
#include "remesh/halo.h"
#include "remesh/halo_cache.h"
#include "remesh/remesh.h"
#include "remesh/carve.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <array>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <thread>

using namespace ecgtwin;

TEST(Bounded, ReturnsTheChildsBytes) {
  EXPECT_EQ(remesh::run_bounded("t", 10, [] { return std::string("a\0b", 3); }), std::string("a\0b", 3));
}

TEST(Bounded, TimeoutBecomesAlgorithmError) {
  try {
    remesh::run_bounded("slow", 0.3, [] { std::this_thread::sleep_for(std::chrono::seconds(20)); return std::string(); });
    FAIL() << "no exception";
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("slow: timed out"), std::string::npos) << e.what();
  }
}

TEST(Bounded, CrashAndExceptionBecomeAlgorithmError) {
  EXPECT_THROW(remesh::run_bounded("crash", 10, [] { std::raise(SIGSEGV); return std::string(); }), AlgorithmError);
  try {
    remesh::run_bounded("w", 10, []() -> std::string { throw std::runtime_error("boom"); });
    FAIL();
  } catch (const AlgorithmError& e) {
    EXPECT_STREQ(e.what(), "w: boom");
  }
}

TEST(Carve, ManifoldDefectsFindsABowTieAndAnOpenEdge) {
  // Two tetrahedra's surfaces meeting at one point (a bow tie): point 0 is not one fan.
  std::vector<std::array<int, 3>> f{{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}, {0, 4, 5}, {0, 5, 6}, {0, 6, 4}, {4, 6, 5}};
  remesh::ManifoldDefects d = remesh::manifold_defects(f, 7);
  EXPECT_TRUE(d.edges.empty());
  ASSERT_EQ(d.points.size(), 1u);
  EXPECT_EQ(d.points[0], 0);
  f.resize(4);
  EXPECT_TRUE(remesh::manifold_defects(f, 7).empty());
  f.pop_back(); // open: edges (1,3), (2,3), (1,2) have one face
  EXPECT_EQ(remesh::manifold_defects(f, 7).edges.size(), 3u);
}

TEST(Carve, CleaningRemovesThinWedgesAndKeepsKeptCells) {
  // A block; the region: a ball of cells plus one single-tet spike; kept cells (tag 11)
  // on one side must never join.
  BlockOptions bo;
  bo.nx = bo.ny = bo.nz = 12;
  bo.origin = {-60, -60, -60};
  bo.size = {120, 120, 120};
  bo.tag = 12;
  TetMesh m = make_block(bo);
  const long nt = m.T.rows();
  std::vector<char> region(size_t(nt), 0), fixed(size_t(nt), 0), addable(size_t(nt), 1);
  for (long t = 0; t < nt; ++t) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) g += m.V.row(m.T(t, k)).transpose() / 4;
    fixed[size_t(t)] = g.norm() < 15;
    region[size_t(t)] = g.norm() < 40;
    if (g.x() > 30) m.tag(t) = 11, addable[size_t(t)] = 0, region[size_t(t)] = 0;
  }
  remesh::CarveOptions o;
  o.min_wedge = 60;
  const remesh::CarveStats st = remesh::clean_region(m, region, fixed, addable, o);
  EXPECT_GE(st.min_wedge, 60);
  for (long t = 0; t < nt; ++t) {
    if (fixed[size_t(t)]) { EXPECT_TRUE(region[size_t(t)]); }
    if (!addable[size_t(t)]) { EXPECT_FALSE(region[size_t(t)]); }
  }
  // The region's boundary is a closed 2-manifold.
  TetMesh marks = m;
  for (long t = 0; t < nt; ++t) marks.tag(t) = region[size_t(t)];
  const Boundary b = interface_between(marks, {1}, {0});
  std::vector<std::array<int, 3>> f;
  for (long i = 0; i < b.F.rows(); ++i) f.push_back({b.F(i, 0), b.F(i, 1), b.F(i, 2)});
  EXPECT_TRUE(remesh::manifold_defects(f, m.V.rows()).empty());
  EXPECT_EQ(long(f.size()), st.boundary_faces);
  // A heart that cannot be kept off the boundary is refused.
  std::vector<char> all(size_t(nt), 1), none(size_t(nt), 0);
  EXPECT_THROW(remesh::clean_region(m, all, all, none, o), AlgorithmError);
}

TEST(Fill, CanonicalKeepsOrientation) {
  remesh::RegionMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  m.T.resize(1, 4);
  m.T << 3, 1, 2, 0; // negative? orient first
  if (tet_signed_volume(m.V.row(3), m.V.row(1), m.V.row(2), m.V.row(0)) < 0) std::swap(m.T(0, 2), m.T(0, 3));
  const remesh::RegionMesh before = m;
  remesh::canonicalize(m, 4);
  EXPECT_EQ(m.T(0, 0), 0);
  EXPECT_GT(tet_signed_volume(m.V.row(m.T(0, 0)), m.V.row(m.T(0, 1)), m.V.row(m.T(0, 2)), m.V.row(m.T(0, 3))), 0);
  // A missing boundary face is reported.
  Tris none(0, 3);
  EXPECT_NE(remesh::check_region(m, none, m.V.topRows(4)), "");
}

namespace {
struct Chain {
  TagTable table = default_tag_table();
  TetMesh model = test::make_heart_in_box();
  remesh::HaloParts parts;
  remesh::HaloDir dir;
  Chain() {
    remesh::HaloOptions o;
    o.max_translation = 8, o.max_rotation = 10, o.max_scale = 1.05, o.margin = 2, o.clearance = 4;
    parts = remesh::carve_halo(model, table, o);
    remesh::write_halo("chain_halo", parts, "synthetic", table);
    dir = remesh::read_halo_dir("chain_halo/halo.json");
  }
};
const Chain& chain() {
  static const Chain c;
  return c;
}

TetMesh moved_heart(const TetMesh& heart, const Eigen::Vector3d& shift, double deg) {
  TetMesh h = heart;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (long v = 0; v < h.V.rows(); ++v) h.V.row(v) = (R * h.V.row(v).transpose() + shift).transpose();
  for (long t = 0; t < h.fibre.rows(); ++t) h.fibre.row(t) = (R * h.fibre.row(t).transpose()).transpose();
  return h;
}

bool same_bits(const Points& a, const Points& b) {
  return a.rows() == b.rows() && std::memcmp(a.data(), b.data(), size_t(a.size()) * sizeof(double)) == 0;
}
} // namespace

TEST(Halo, SplitsTheModelIntoUnchangedCells) {
  const Chain& c = chain();
  const remesh::HaloParts& p = c.parts;
  EXPECT_EQ(p.heart.T.rows(), (c.model.tag.array() <= 2).count());
  // Outer cells are the model's cells, bit for bit; outer + heart + halo = the model.
  EXPECT_EQ(p.outer.T.rows() + p.heart.T.rows() + p.halo_cells, c.model.T.rows());
  for (long t = 0; t < p.outer.T.rows(); ++t) {
    const int parent = p.outer_cell_parent(t);
    ASSERT_GE(parent, 0);
    EXPECT_EQ(p.outer.tag(t), c.model.tag(parent));
    for (int k = 0; k < 4; ++k) EXPECT_EQ(p.outer_point_parent(p.outer.T(t, k)), c.model.T(parent, k));
  }
  for (long v = 0; v < p.outer.V.rows(); ++v)
    EXPECT_TRUE((p.outer.V.row(v).array() == c.model.V.row(p.outer_point_parent(v)).array()).all());
  // The outer's boundary = the box + the halo boundary (closed, read back the same).
  const Boundary b = boundary_of(c.dir.outer, {12});
  long inner = 0;
  for (long f = 0; f < b.F.rows(); ++f)
    if (c.dir.outer.V.row(b.F(f, 0)).cwiseAbs().maxCoeff() < 119.999 || c.dir.outer.V.row(b.F(f, 1)).cwiseAbs().maxCoeff() < 119.999 ||
        c.dir.outer.V.row(b.F(f, 2)).cwiseAbs().maxCoeff() < 119.999) ++inner;
  EXPECT_EQ(inner, c.dir.boundary_triangles.rows());
  EXPECT_TRUE(check_surface(c.dir.boundary.V, c.dir.boundary.F).closed());
  EXPECT_GE(p.carve.min_wedge, 60);
  ASSERT_FALSE(p.cut.empty());
  EXPECT_EQ(p.cut[0].tag, 12);
  EXPECT_EQ(p.cut[0].cells, p.halo_cells);
  EXPECT_EQ(c.dir.ball.radius, p.ball.radius);
  EXPECT_GE(p.reference.distance, p.clearance);
}

bool same_mesh(const TetMesh& a, const TetMesh& b) {
  auto same = [](const auto& x, const auto& y) {
    return x.rows() == y.rows() && x.cols() == y.cols() && std::memcmp(x.data(), y.data(), size_t(x.size()) * sizeof(*x.data())) == 0;
  };
  auto same_arrays = [&](const DataArrays& x, const DataArrays& y) {
    if (x.size() != y.size()) return false;
    for (auto i = x.begin(), j = y.begin(); i != x.end(); ++i, ++j)
      if (i->first != j->first || !same(i->second, j->second)) return false;
    return true;
  };
  return same(a.V, b.V) && same(a.T, b.T) && same(a.tag, b.tag) && same(a.fibre, b.fibre) && same(a.sheet, b.sheet) &&
         same_arrays(a.point_data, b.point_data) && same_arrays(a.cell_data, b.cell_data);
}

TEST(Halo, BinaryCopiesReadAsTheVtuFiles) {
  const Chain& c = chain();
  // The folder's outer.bin / heart.bin give the meshes of outer.vtu / heart.vtu bit for bit.
  EXPECT_TRUE(same_mesh(c.dir.outer, read_mesh("chain_halo/outer.vtu")));
  EXPECT_TRUE(same_mesh(c.dir.heart, read_mesh("chain_halo/heart.vtu")));
  EXPECT_FALSE(c.dir.outer.cell_data.empty());
  EXPECT_FALSE(c.dir.heart.point_data.empty());
  std::int64_t bytes = 0;
  const TetMesh outer = remesh::read_mesh_cache("chain_halo/outer.bin", bytes);
  EXPECT_TRUE(same_mesh(outer, c.dir.outer));
  EXPECT_EQ(bytes, std::int64_t(std::filesystem::file_size("chain_halo/outer.vtu")));
  // A copy whose VTU file changed size is not used; a truncated copy is refused.
  std::filesystem::create_directories("cache_halo");
  for (const char* f : {"halo.json", "outer.vtu", "heart.vtu", "boundary.vtp", "outer.bin", "heart.bin"})
    std::filesystem::copy_file(std::string("chain_halo/") + f, std::string("cache_halo/") + f, std::filesystem::copy_options::overwrite_existing);
  TetMesh changed = c.dir.outer;
  changed.cell_data["extra"] = DataArray::Constant(changed.T.rows(), 1, 7.0);
  write_mesh("cache_halo/outer.vtu", changed);
  EXPECT_TRUE(same_mesh(remesh::read_halo_dir("cache_halo/halo.json").outer, read_mesh("cache_halo/outer.vtu")));
  const std::string bin = read_file("cache_halo/heart.bin");
  write_atomically("cache_halo/heart.bin", [&](std::ostream& os) { os << bin.substr(0, bin.size() / 2); });
  EXPECT_THROW(remesh::read_halo_dir("cache_halo/halo.json"), FormatError);
}

TEST(Remesh, ConformsExactlyByIds) {
  const Chain& c = chain();
  const TetMesh heart = moved_heart(c.dir.heart, {3, -2, 4}, 6);
  remesh::RemeshReport r;
  const TetMesh m = remesh::remesh_variant(c.dir, heart, c.table, {}, r);
  const long no = c.dir.outer.V.rows(), nh = heart.V.rows(), to = c.dir.outer.T.rows(), th = heart.T.rows();
  // Outer and heart points and cells identical, same ids.
  EXPECT_TRUE(same_bits(m.V.topRows(no), c.dir.outer.V));
  EXPECT_TRUE(same_bits(m.V.middleRows(no, nh), heart.V));
  EXPECT_TRUE(m.T.topRows(to) == c.dir.outer.T);
  EXPECT_TRUE(m.T.middleRows(to, th) == (heart.T.array() + int(no)).matrix());
  EXPECT_TRUE(m.tag.head(to) == c.dir.outer.tag);
  EXPECT_TRUE(m.tag.segment(to, th) == heart.tag);
  EXPECT_TRUE((m.tag.tail(m.T.rows() - to - th).array() == 13).all());
  EXPECT_TRUE(m.fibre.middleRows(to, th) == heart.fibre);
  EXPECT_TRUE(m.cell_data.at("region_id").topRows(to) == c.dir.outer.cell_data.at("region_id"));
  EXPECT_TRUE(m.point_data.at("potential").middleRows(no, nh) == heart.point_data.at("potential"));
  // No duplicate points.
  std::vector<std::array<double, 3>> pts;
  for (long v = 0; v < m.V.rows(); ++v) pts.push_back({m.V(v, 0), m.V(v, 1), m.V(v, 2)});
  std::sort(pts.begin(), pts.end());
  EXPECT_EQ(std::adjacent_find(pts.begin(), pts.end()), pts.end());
  // Every face is used by 1 (model boundary) or 2 tets; every sphere and heart-surface
  // triangle by exactly one halo tet and one outer/heart tet.
  const auto faces = sorted_tet_faces(m.T);
  std::map<std::array<int, 3>, std::vector<int>> users;
  for (const auto& f : faces) users[{f.v[0], f.v[1], f.v[2]}].push_back(int(f.code / 4));
  for (const auto& [f, u] : users) {
    ASSERT_LE(u.size(), 2u);
    if (u.size() == 1) {
      EXPECT_LT(u[0], to + th) << "a halo face on the model boundary";
    }
  }
  auto check_interface = [&](const Tris& F, int offset) {
    for (long f = 0; f < F.rows(); ++f) {
      std::array<int, 3> k{F(f, 0) + offset, F(f, 1) + offset, F(f, 2) + offset};
      std::sort(k.begin(), k.end());
      const auto& u = users.at(k);
      ASSERT_EQ(u.size(), 2u);
      // one new halo tet (index >= to + th) and one outer (< to) or heart tet
      EXPECT_EQ((u[0] >= to + th) + (u[1] >= to + th), 1);
      EXPECT_EQ(std::min(u[0], u[1]) < to, offset == 0);
    }
  };
  check_interface(c.dir.boundary_triangles, 0);
  check_interface(heart_surface(heart, c.table), int(no));
  // Quality.
  const TetQuality q = tet_quality(m.V, m.T);
  EXPECT_GT(q.volume.minCoeff(), 0);
  double halo_min = 180;
  for (long t = to + th; t < m.T.rows(); ++t) halo_min = std::min(halo_min, q.min_dihedral(t));
  EXPECT_GE(halo_min, 12.0) << r.method;
  std::printf("synthetic: %s, %ld halo tets, min dihedral %.2f deg\n", r.method.c_str(), r.halo_tets, halo_min);
  EXPECT_EQ(halo_min, r.final.min_dihedral);
  EXPECT_NEAR(r.final.total_volume + q.volume.head(to + th).sum(), 240.0 * 240 * 240, 1e-6 * 240 * 240 * 240);
}

TEST(Remesh, IsDeterministic) {
  const Chain& c = chain();
  const TetMesh heart = moved_heart(c.dir.heart, {-4, 1, 2}, -5);
  remesh::RemeshReport r1, r2;
  // The default path: Gmsh Delaunay + the optimiser (no HXT, which is not byte-deterministic).
  const TetMesh a = remesh::remesh_variant(c.dir, heart, c.table, {}, r1);
  const TetMesh b = remesh::remesh_variant(c.dir, heart, c.table, {}, r2);
  EXPECT_EQ(r1.method, "gmsh delaunay + optimize");
  EXPECT_TRUE(same_bits(a.V, b.V));
  EXPECT_TRUE(a.T == b.T);
  // The overload that takes the outer part in (no copy) assembles the same model, every array.
  remesh::HaloDir taken = c.dir;
  remesh::RemeshReport r3;
  const TetMesh d = remesh::remesh_variant(std::move(taken), heart, c.table, {}, r3);
  EXPECT_EQ(taken.outer.T.rows(), 0);
  EXPECT_TRUE(same_bits(a.V, d.V));
  EXPECT_TRUE(a.T == d.T);
  EXPECT_TRUE(a.tag == d.tag);
  EXPECT_TRUE(same_bits(a.fibre, d.fibre));
  EXPECT_TRUE(same_bits(a.sheet, d.sheet));
  EXPECT_EQ(a.fibre.rows(), a.T.rows());
  EXPECT_TRUE(a.point_data == d.point_data);
  EXPECT_TRUE(a.cell_data == d.cell_data);
  EXPECT_EQ(a.cell_data.at("region_id").rows(), a.T.rows());
  EXPECT_EQ(a.point_data.at("potential").rows(), a.V.rows());
}

TEST(Remesh, RefusesAHeartWithinTheClearanceBeforeMeshing) {
  const Chain& c = chain();
  const TetMesh heart = moved_heart(c.dir.heart, {30, 0, 0}, 0);
  remesh::RemeshReport r;
  try {
    remesh::remesh_variant(c.dir, heart, c.table, {}, r);
    FAIL() << "accepted";
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("remesh: clearance"), std::string::npos) << e.what();
    EXPECT_EQ(r.seconds_gmsh, 0);
  }
}

TEST(Remesh, RefusesAnotherConnectivity) {
  const Chain& c = chain();
  TetMesh heart = c.dir.heart;
  std::swap(heart.T(0, 0), heart.T(0, 1));
  remesh::RemeshReport r;
  EXPECT_THROW(remesh::remesh_variant(c.dir, heart, c.table, {}, r), UsageError);
}

namespace {
// The faces of a region mesh with one tet (its boundary), in local ids.
Tris one_sided_faces(const Tets& T) {
  std::map<std::array<int, 3>, std::pair<int, std::array<int, 3>>> faces;
  for (long t = 0; t < T.rows(); ++t)
    for (int k = 0; k < 4; ++k) {
      std::array<int, 3> f{}, s{};
      for (int i = 0, j = 0; i < 4; ++i)
        if (i != k) f[size_t(j++)] = T(t, i);
      s = f;
      std::sort(s.begin(), s.end());
      auto& e = faces[s];
      ++e.first, e.second = f;
    }
  std::vector<std::array<int, 3>> out;
  for (const auto& [key, e] : faces)
    if (e.first == 1) out.push_back(e.second);
  Tris F(long(out.size()), 3);
  for (size_t i = 0; i < out.size(); ++i) F.row(long(i)) << out[i][0], out[i][1], out[i][2];
  return F;
}
} // namespace

TEST(Morph, ReferenceRoundTripsAndZeroDisplacementIsTheReference) {
  const Chain& c = chain();
  remesh::RemeshReport r;
  const remesh::HaloReference ref = remesh::make_reference(c.dir, c.table, remesh::RemeshOptions{}, r);
  EXPECT_GE(r.final.min_dihedral, 12);
  EXPECT_EQ(ref.boundary_points, c.dir.boundary_points);
  remesh::write_reference("morph_ref.bin", ref);
  const remesh::HaloReference back = remesh::read_reference("morph_ref.bin");
  EXPECT_EQ(back.boundary_points, ref.boundary_points);
  EXPECT_EQ(back.heart_points, ref.heart_points);
  EXPECT_TRUE(same_bits(back.mesh.V, ref.mesh.V));
  EXPECT_EQ(back.mesh.T, ref.mesh.T);
  // Version 2 keeps the heart surface and the heart tags it was taken for.
  EXPECT_TRUE(ref.heart_triangles == heart_surface(c.dir.heart, c.table));
  EXPECT_TRUE(back.heart_triangles == ref.heart_triangles);
  const std::vector<int> heart_tags = c.table.of(heart_tissues());
  EXPECT_TRUE(back.heart_tags == Eigen::Map<const Eigen::VectorXi>(heart_tags.data(), long(heart_tags.size())));
  {
    // A version-1 file (no tags, no triangles) is still read, the same but for those.
    remesh::HaloReference v1 = ref;
    v1.heart_tags.resize(0), v1.heart_triangles.resize(0, 3);
    remesh::write_reference("morph_ref_v1.bin", v1);
    std::string bytes = read_file("morph_ref_v1.bin");
    bytes.replace(15, 1, "1");
    bytes.erase(16 + 4 * 8, 2 * 8);  // the two counts of version 2 (both 0)
    write_atomically("morph_ref_v1.bin", [&](std::ostream& os) { os << bytes; });
    const remesh::HaloReference old = remesh::read_reference("morph_ref_v1.bin");
    EXPECT_TRUE(same_bits(old.mesh.V, ref.mesh.V));
    EXPECT_EQ(old.mesh.T, ref.mesh.T);
    EXPECT_EQ(old.heart_points, ref.heart_points);
    EXPECT_EQ(old.heart_triangles.rows(), 0);
    // Heart triangles that do not use exactly the listed heart points are refused.
    remesh::HaloReference wrong = ref;
    wrong.heart_triangles = ref.heart_triangles.topRows(ref.heart_triangles.rows() / 2);
    remesh::write_reference("morph_ref_bad.bin", wrong);
    EXPECT_THROW(remesh::read_reference("morph_ref_bad.bin"), FormatError);
  }
  // The heart surface where it is: the Laplacian's right-hand side is zero, so the morph
  // returns the reference bit for bit in one step.
  const long ns = ref.boundary_points.size(), nh = ref.heart_points.size();
  const Tris boundary = one_sided_faces(ref.mesh.T);
  remesh::MorphOptions mo;
  remesh::MorphReport mr;
  const remesh::RegionMesh m = remesh::morph_halo(ref, ref.mesh.V.middleRows(ns, nh), boundary, mo, mr);
  EXPECT_EQ(mr.steps, 1);
  EXPECT_EQ(mr.solves, 1);
  EXPECT_TRUE(same_bits(m.V, ref.mesh.V));
  EXPECT_EQ(m.T, ref.mesh.T);
  // A heart surface moved by 3 mm: moved bit for bit, the halo boundary kept, nothing inverted.
  Points moved = ref.mesh.V.middleRows(ns, nh);
  moved.col(0).array() += 3.0;
  remesh::MorphReport mr2;
  const remesh::RegionMesh m2 = remesh::morph_halo(ref, moved, boundary, mo, mr2);
  EXPECT_TRUE(same_bits(m2.V.middleRows(ns, nh), moved));
  EXPECT_TRUE(same_bits(m2.V.topRows(ns), ref.mesh.V.topRows(ns)));
  EXPECT_EQ(remesh::check_region(m2, boundary, m2.V.topRows(ns + nh)), "");
  // Wrong inputs: a heart surface of another size; a file that is not a reference.
  EXPECT_THROW(remesh::morph_halo(ref, moved.topRows(nh - 1), boundary, mo, mr2), UsageError);
  remesh::write_reference("morph_ref.bin", ref);
  std::FILE* f = std::fopen("morph_ref.bin", "r+b");
  ASSERT_NE(f, nullptr);
  std::fputs("NOT-A-REFERENCE!", f);
  std::fclose(f);
  EXPECT_THROW(remesh::read_reference("morph_ref.bin"), FormatError);
}

namespace {
// The region between two axis-aligned cube surfaces (boundary of make_block meshes): the
// outer one [0, 10]^3 and the hole [3, 7]^3, in one point space.
struct BoxRegion {
  Points P;
  Tris outside, hole;
};
// `hole_origin` moves the hole (e.g. through the outer surface); `pinched`: the hole is two
// of its four x-y columns, diagonal, which meet only along the edge x = y = centre.
BoxRegion box_region(const Eigen::Vector3d& hole_origin = {3, 3, 3}, bool pinched = false) {
  BlockOptions a, b;
  a.nx = a.ny = a.nz = 4, a.size = {10, 10, 10};
  b.nx = b.ny = b.nz = 2, b.origin = hole_origin, b.size = {4, 4, 4};
  const TetMesh ma = make_block(a);
  TetMesh mb = make_block(b);
  if (pinched)
    for (long t = 0; t < mb.T.rows(); ++t) {
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      for (int k = 0; k < 4; ++k) g += mb.V.row(mb.T(t, k)).transpose() / 4.0;
      mb.tag(t) = (g.x() < hole_origin.x() + 2) == (g.y() < hole_origin.y() + 2) ? 1 : 2;
    }
  const Boundary ba = boundary_of(ma, {1}), bb = boundary_of(mb, {1});
  // Only the surface points (a fill takes every point given as a boundary node).
  BoxRegion r;
  std::vector<int> id(size_t(ma.V.rows() + mb.V.rows()), -1);
  std::vector<Eigen::RowVector3d> pts;
  auto take = [&](const Tris& F, int offset, const Points& V) {
    Tris out(F.rows(), 3);
    for (long f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        int& v = id[size_t(F(f, k) + offset)];
        if (v < 0) v = int(pts.size()), pts.push_back(V.row(F(f, k)));
        out(f, k) = v;
      }
    return out;
  };
  r.outside = take(ba.F, 0, ma.V);
  r.hole = take(bb.F, int(ma.V.rows()), mb.V);
  r.P.resize(long(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) r.P.row(long(i)) = pts[i];
  return r;
}
} // namespace

// Issue 21 item 4: a Gmsh failure on a valid boundary falls back (here the first attempt
// fails on an unknown Gmsh option) and the result conforms; the note says what failed.
TEST(Fill, FallsBackWhenGmshFails) {
  const BoxRegion r = box_region();
  remesh::FillOptions o;
  o.seconds = 60;
  o.set = {{"Mesh.NoSuchOption", 1}};
  EXPECT_THROW(remesh::fill_region(r.P, r.outside, {r.hole}, o), AlgorithmError);
  std::string note;
  const remesh::RegionMesh m = remesh::fill_region_with_fallback(r.P, r.outside, {r.hole}, o, note);
  Tris all(r.outside.rows() + r.hole.rows(), 3);
  all << r.outside, r.hole;
  EXPECT_EQ(remesh::check_region(m, all, r.P), "");
  EXPECT_NE(note.find("gmsh delaunay failed"), std::string::npos) << note;
  EXPECT_NE(note.find("succeeded"), std::string::npos) << note;
}

// A face that is not covered is named with its ids, where it is and which surface.
TEST(Fill, NonConformingFaceIsNamedWithItsPlace) {
  const BoxRegion r = box_region();
  std::string note;
  const remesh::RegionMesh m = remesh::fill_region_with_fallback(r.P, r.outside, {r.hole}, {}, note);
  EXPECT_EQ(note, "");
  // One more "heart surface" triangle that no tet has: it is the only failure.
  Tris all(r.outside.rows() + r.hole.rows() + 1, 3);
  all << r.outside, r.hole, Eigen::RowVector3i(0, r.hole(0, 0), r.hole(0, 1));
  EXPECT_EQ(remesh::check_region(m, all.topRows(all.rows() - 1), r.P), "");
  const std::string bad = remesh::check_region(m, all, r.P, r.outside.rows());
  EXPECT_NE(bad.find("used by 0 tets"), std::string::npos) << bad;
  EXPECT_NE(bad.find(" mm, heart surface)"), std::string::npos) << bad;
}

// The boundary is checked around Gmsh (remesh/boundary_check.h): a valid one has no
// finding; a pinched heart surface (two pieces meeting along an edge: what a non-manifold
// heart submesh gives) is named but still meshed (the region fills the notches) and the
// result conforms; a heart surface through the outer boundary is refused before meshing,
// naming an outer boundary face and a heart surface face and where.
TEST(Fill, BoundaryDefectsAreNamed) {
  const BoxRegion ok = box_region();
  const remesh::BoundaryDiagnosis good = remesh::diagnose_region_boundary(ok.P, ok.outside, {ok.hole});
  EXPECT_EQ(good.fatal, "");
  EXPECT_EQ(good.nonmanifold, "");
  const BoxRegion pinched = box_region({3, 3, 3}, true);
  const remesh::BoundaryDiagnosis p = remesh::diagnose_region_boundary(pinched.P, pinched.outside, {pinched.hole});
  EXPECT_EQ(p.fatal, "");
  EXPECT_NE(p.nonmanifold.find("the heart surface has"), std::string::npos) << p.nonmanifold;
  EXPECT_NE(p.nonmanifold.find("non-manifold edge"), std::string::npos) << p.nonmanifold;
  EXPECT_NE(p.nonmanifold.find("at (5.00, 5.00,"), std::string::npos) << p.nonmanifold;  // on the pinch x = y = 5
  std::string note;
  if (remesh::gmsh_built()) {  // (the refusals below come before Gmsh, in every build)
    const remesh::RegionMesh m = remesh::fill_region_with_fallback(pinched.P, pinched.outside, {pinched.hole}, {}, note);
    Tris all(pinched.outside.rows() + pinched.hole.rows(), 3);
    all << pinched.outside, pinched.hole;
    EXPECT_EQ(remesh::check_region(m, all, pinched.P), "");
  }
  for (const Eigen::Vector3d& origin : {Eigen::Vector3d(8, 3, 3), Eigen::Vector3d(3, -1.5, 4), Eigen::Vector3d(2.5, 3, 7.25)}) {
    const BoxRegion through = box_region(origin);
    const std::string x = remesh::diagnose_region_boundary(through.P, through.outside, {through.hole}).fatal;
    EXPECT_NE(x.find("pair(s) of boundary faces intersect, e.g. outer boundary face ("), std::string::npos) << x;
    EXPECT_NE(x.find(" and heart surface face ("), std::string::npos) << x;
    try {
      remesh::fill_region_with_fallback(through.P, through.outside, {through.hole}, {}, note);
      ADD_FAILURE() << "a heart surface through the outer boundary must be refused";
    } catch (const AlgorithmError& e) {
      EXPECT_NE(std::string(e.what()).find("the region's boundary cannot be meshed: "), std::string::npos) << e.what();
    }
  }
  // A hole inside, close to but off the outer surface, is valid; an open hole is refused.
  const BoxRegion near = box_region({5.9, 3, 3});
  EXPECT_EQ(remesh::diagnose_region_boundary(near.P, near.outside, {near.hole}).fatal, "");
  const std::string open = remesh::diagnose_region_boundary(ok.P, ok.outside, {ok.hole.topRows(ok.hole.rows() - 1)}).fatal;
  EXPECT_NE(open.find("the heart surface has 3 open edge(s)"), std::string::npos) << open;
}
