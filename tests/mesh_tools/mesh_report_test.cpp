// mesh_report / surface_report / resolve_tags on the block mesh.
#include "geometry/boundary.h"
#include "core/errors.h"
#include "geometry/make_block.h"
#include "geometry/mesh_report.h"
#include "geometry/submesh.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace ecgtwin;

TEST(MeshReport, VolumeReportValues) {
  BlockOptions o;
  o.nx = 2; o.ny = 2; o.nz = 2;
  o.size = {2, 2, 2};
  TetMesh m = make_block(o);
  m.tag.head(6).setConstant(3);
  const nlohmann::json r = mesh_report(m, default_tag_table());
  EXPECT_TRUE(r.at("valid").get<bool>());
  EXPECT_EQ(r.at("units").at("length"), "mm");
  EXPECT_EQ(r.at("cells"), 48);
  ASSERT_EQ(r.at("tags").size(), 2u);
  EXPECT_EQ(r["tags"][0]["tag"], 1);
  EXPECT_EQ(r["tags"][0]["tissue"], "myocardium");
  EXPECT_EQ(r["tags"][0]["cells"], 42);
  EXPECT_NEAR(r["tags"][1]["volume"].get<double>(), 1.0, 1e-12);  // one unit cube
  EXPECT_EQ(r["tags"][1]["tissue"], "rv_blood");
  EXPECT_EQ(r.at("defects").size(), 11u);
  EXPECT_FALSE(r.contains("first_defect"));
  const std::string text = format_report(r);
  EXPECT_NE(text.find("valid: yes"), std::string::npos);
  EXPECT_NE(text.find("rv_blood"), std::string::npos);
}

TEST(MeshReport, InvalidVolumeNamesFirstDefect) {
  TetMesh m = make_block({});
  std::swap(m.T(5, 0), m.T(5, 1));
  const nlohmann::json r = mesh_report(m, default_tag_table());
  EXPECT_FALSE(r.at("valid").get<bool>());
  EXPECT_EQ(r.at("first_defect"), "inverted_tets: 1 (tet 5)");
  EXPECT_NE(format_report(r).find("inverted_tets: 1 (tet 5)"), std::string::npos);
}

TEST(MeshReport, SurfaceReportClosedAndOpen) {
  const TetMesh m = make_block({});
  SurfaceMesh s = to_surface(m, boundary_of(m, {1}));
  nlohmann::json r = surface_report(s, default_tag_table());
  EXPECT_TRUE(r.at("valid").get<bool>());
  EXPECT_TRUE(r.at("closed").get<bool>());
  EXPECT_NEAR(r.at("enclosed_volume").get<double>(), 1000.0, 1e-9);
  s.F.conservativeResize(s.F.rows() - 1, 3);  // remove a face: open, still valid
  s.label.conservativeResize(s.F.rows());
  r = surface_report(s, default_tag_table());
  EXPECT_TRUE(r.at("valid").get<bool>());
  EXPECT_FALSE(r.at("closed").get<bool>());
  EXPECT_EQ(r.at("boundary_edges").at("count"), 3);
  std::swap(s.F(0, 1), s.F(0, 2));  // flip a face: misoriented edges, invalid
  r = surface_report(s, default_tag_table());
  EXPECT_FALSE(r.at("valid").get<bool>());
  EXPECT_EQ(r.at("first_defect").get<std::string>().rfind("misoriented_edges", 0), 0u);
}

TEST(ResolveTags, NumbersAndNames) {
  const TagTable t = default_tag_table();
  EXPECT_EQ(resolve_tags({"lv_blood", "1", "myocardium"}, t), (std::vector<int>{1, 2}));
  EXPECT_EQ(resolve_tags({"42"}, t), (std::vector<int>{42}));
  EXPECT_THROW(resolve_tags({"spleen"}, t), UsageError);
  EXPECT_THROW(resolve_tags({"3x"}, t), UsageError);
}
