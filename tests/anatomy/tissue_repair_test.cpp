// Checks after meshing (anatomy/tissue_repair.h): a tissue whose two pieces meet only
// along an edge (a 2x2x1 checkerboard of cubes) has non-manifold edges; the repair
// re-tags the tets around them and every submesh is then valid; with nothing re-taggable
// the check refuses, naming the submesh, the defect and where.
#include "anatomy/tissue_repair.h"
#include "core/errors.h"
#include "geometry/make_block.h"
#include "geometry/mesh_defects.h"
#include "geometry/submesh.h"
#include "geometry/tag_table.h"

#include <gtest/gtest.h>

using namespace ecgtwin;
using namespace ecgtwin::anatomy;

namespace {

// 2 x 2 x 2 cubes of 1 mm: cubes (0,0,z) and (1,1,z) are tag 1, the others tag 12.
TetMesh checkerboard() {
  BlockOptions o;
  o.nx = o.ny = 2, o.nz = 2, o.size = {2, 2, 2}, o.tag = 12;
  TetMesh m = make_block(o);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) g += m.V.row(m.T(t, k)).transpose() / 4.0;
    if ((g.x() < 1) == (g.y() < 1)) m.tag(t) = 1;
  }
  return m;
}

long nonmanifold(const TetMesh& m, int tag) {
  const MeshDefects d = validate_mesh(extract_submesh(m, {tag}).mesh);
  return d.nonmanifold_edges.count + d.nonmanifold_vertices.count;
}

} // namespace

TEST(TissueRepair, PinchedTissueIsRepaired) {
  TetMesh m = checkerboard();
  ASSERT_GT(nonmanifold(m, 1), 0);  // the two tag-1 columns meet along the edge x = y = 1
  ASSERT_GT(nonmanifold(m, 12), 0); // and so do the two tag-12 columns
  const std::vector<TissueGroup> groups{{"wall", {1}}, {"torso", {12}}};
  const TissueRepairReport r = repair_tissue_submeshes(m, groups);
  EXPECT_GT(r.retagged, 0);
  EXPECT_GT(r.edges, 0);
  EXPECT_EQ(nonmanifold(m, 1), 0);
  EXPECT_EQ(nonmanifold(m, 12), 0);
  EXPECT_NO_THROW(check_tissue_submeshes(m, groups));
  // Only tets around the pinch changed: every tet touching the far corners keeps its tag.
  const TetMesh before = checkerboard();
  long changed = 0;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) changed += m.tag(t) != before.tag(t);
  EXPECT_EQ(changed, r.retagged);
  EXPECT_LT(changed, m.T.rows() / 2);
}

TEST(TissueRepair, UnrepairableDefectIsRefusedWithItsPlace) {
  TetMesh m = checkerboard();
  const std::vector<TissueGroup> groups{{"wall", {1}}};
  const TissueRepairReport r = repair_tissue_submeshes(m, groups, {5}); // no tet may change
  EXPECT_EQ(r.retagged, 0);
  try {
    check_tissue_submeshes(m, groups);
    FAIL() << "a pinched submesh must be refused";
  } catch (const AlgorithmError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("the wall submesh has"), std::string::npos) << w;
    EXPECT_NE(w.find("non-manifold edges after repair"), std::string::npos) << w;
    EXPECT_NE(w.find("at (1.00, 1.00,"), std::string::npos) << w;
  }
}

// A group's own `retaggable` replaces the call's list: with only tags that offer no fix
// the pinch stays (and is refused, naming the group); with the two tags of the pinch it
// is repaired even when the call's list forbids every change.
TEST(TissueRepair, GroupRetaggableReplacesTheCallsList) {
  TetMesh m = checkerboard();
  const TetMesh before = m;
  const TissueRepairReport none = repair_tissue_submeshes(m, {{"torso", {12}, {12, 5}}});
  EXPECT_EQ(none.retagged, 0);
  EXPECT_EQ(m.tag, before.tag);
  EXPECT_THROW(check_tissue_submeshes(m, {{"torso", {12}}}), AlgorithmError);
  const TissueRepairReport fixed = repair_tissue_submeshes(m, {{"torso", {12}, {1, 12}}}, {5});
  EXPECT_GT(fixed.retagged, 0);
  EXPECT_EQ(nonmanifold(m, 12), 0);
  EXPECT_NO_THROW(check_tissue_submeshes(m, {{"torso", {12}}}));
}

// organ_groups: pinched lungs (tag 7) against the torso (12) are repaired; against the
// myocardium (1) nothing may change (the heart is left alone) and the check refuses.
TEST(TissueRepair, OrganGroupsLeaveTheHeartAlone) {
  namespace t = default_tag;
  for (const int other : {t::torso, t::myocardium}) {
    TetMesh m = checkerboard();
    for (Eigen::Index c = 0; c < m.T.rows(); ++c) m.tag(c) = m.tag(c) == 1 ? t::lungs : other;
    const TetMesh before = m;
    const TissueRepairReport r = repair_tissue_submeshes(m, organ_groups());
    if (other == t::torso) {
      EXPECT_GT(r.retagged, 0);
      EXPECT_EQ(nonmanifold(m, t::lungs), 0);
      EXPECT_NO_THROW(check_tissue_submeshes(m, organ_groups()));
    } else {
      EXPECT_EQ(m.tag, before.tag);
      EXPECT_THROW(check_tissue_submeshes(m, organ_groups()), AlgorithmError);
    }
  }
}
