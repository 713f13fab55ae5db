// Electrode placement on synthetic torsos: (z, phi) -> point -> (z, phi) round trip,
// Embree hits against a brute-force ray-triangle test, nearest nodes against a full
// scan, the standard layout, the study's perturbations, the grid and bad input.
#include "coords/electrode_sets.h"
#include "coords/utc_io.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/json_file.h"
#include "synthetic_torso.h"

#include <algorithm>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <random>

using namespace ecgtwin;
using namespace ecgtwin::coords;
using ecgtwin::test::TorsoSpec;

namespace {

struct Fixture {
  TorsoSpec spec;
  SurfaceMesh skin;
  Utc utc;
  explicit Fixture(bool tilted) {
    spec.dent = 0.3;
    spec.rim_slant = 20;
    if (tilted) {
      spec.R = Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
      spec.shift = Eigen::Vector3d(100, -200, 900);
    }
    skin = test::make_torso(spec);
    UtcOptions o;
    o.si = spec.R * Eigen::Vector3d::UnitZ();
    o.anterior = spec.R * Eigen::Vector3d::UnitY();
    utc = compute_utc(skin, o);
  }
};

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

} // namespace

TEST(Electrodes, RoundTripZPhiPointZPhi) {
  for (bool tilted : {false, true}) {
    Fixture f(tilted);
    const SkinPlacer placer(f.skin, f.utc.frame);
    double worst = 0;
    for (int i = 0; i <= 20; ++i)
      for (int j = 0; j < 40; ++j) {
        const double z = i / 20.0, phi = -1 + j / 20.0;
        const Placed p = placer.place("V1", z, phi);
        worst = std::max({worst, std::abs(p.z - z), std::abs(std::remainder(p.phi - phi, 2.0))});
      }
    EXPECT_LT(worst, 1e-6) << (tilted ? "tilted" : "upright");
  }
}

TEST(Electrodes, EmbreeAgreesWithBruteForce) {
  // The torso plus a smaller inner tube: rays from the axis cross the inner tube first,
  // so the outermost hit is not the first one.
  TorsoSpec outer, inner;
  outer.dent = 0.45;
  inner.a = 60;
  inner.b = 50;
  inner.seg = 40;
  inner.rings = 12;
  inner.shift = Eigen::Vector3d(0, 0, 100);
  inner.height = 200;
  SurfaceMesh o = test::make_torso(outer), in = test::make_torso(inner);
  SurfaceMesh both;
  both.V.resize(o.V.rows() + in.V.rows(), 3);
  both.V << o.V, in.V;
  both.F.resize(o.F.rows() + in.F.rows(), 3);
  both.F << o.F, (in.F.array() + int(o.V.rows())).matrix();
  const SurfaceScene scene(both.V, both.F);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  int hits = 0, misses = 0, both_crossed = 0;
  for (int k = 0; k < 600; ++k) {
    const Eigen::Vector3d org(30 * U(rng), 30 * U(rng), 210 + 250 * U(rng));
    const Eigen::Vector3d dir(U(rng), U(rng), 0.6 * U(rng));
    const auto e = scene.outermost(org, dir);
    const auto b = outermost_brute_force(both.V, both.F, org, dir);
    ASSERT_EQ(bool(e), bool(b)) << "ray " << k;
    if (!e) {
      ++misses;
      continue;
    }
    ++hits;
    EXPECT_NEAR(e->t, b->t, 1e-9 * (1 + b->t)) << "ray " << k;
    EXPECT_LT((e->point - b->point).norm(), 1e-6) << "ray " << k;
    // The inner tube lies inside the torso: whenever the ray crosses the torso wall, the
    // outermost hit is on the torso even if the tube was crossed first.
    const bool wall = bool(outermost_brute_force(o.V, o.F, org, dir));
    const bool tube = bool(outermost_brute_force(in.V, in.F, org, dir));
    if (wall) {
      EXPECT_LT(e->triangle, int(o.F.rows())) << "ray " << k;
    }
    if (wall && tube) ++both_crossed;
  }
  EXPECT_GT(both_crossed, 50) << "rays crossing the tube before the torso";
  EXPECT_GT(hits, 300);
  EXPECT_GT(misses, 10) << "some rays leave through the open ends";
}

TEST(Electrodes, NearestNodeIsTheClosestPoint) {
  Fixture f(true);
  const NearestNode nn(f.skin.V);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-400, 400);
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d p = f.spec.shift + Eigen::Vector3d(U(rng), U(rng), U(rng) + 200);
    Eigen::Index best;
    (f.skin.V.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&best);
    const int got = nn.nearest(p);
    EXPECT_NEAR((f.skin.V.row(got).transpose() - p).norm(), (f.skin.V.row(best).transpose() - p).norm(), 1e-12);
  }
}

TEST(Electrodes, StandardLayoutOnTheTorso) {
  Fixture f(false);
  const auto layout = standard_layout();
  ASSERT_EQ(layout.size(), 9u);
  const SkinPlacer placer(f.skin, f.utc.frame);
  std::map<std::string, Placed> e;
  for (const auto& s : layout) e[s.name] = placer.place(s.name, s.z, s.phi);
  // Model frame: x = subject's left, y = anterior, z = superior.
  EXPECT_LT(e["V1"].xyz.x(), 0);
  EXPECT_GT(e["V2"].xyz.x(), 0);
  EXPECT_NEAR(e["V1"].xyz.x(), -e["V2"].xyz.x(), 1e-6);
  EXPECT_GT(e["V1"].xyz.z(), e["V4"].xyz.z());
  EXPECT_NEAR(e["V4"].xyz.z(), e["V6"].xyz.z(), 1e-6);
  EXPECT_GT(e["V6"].xyz.x(), e["V5"].xyz.x());
  EXPECT_GT(e["V5"].xyz.x(), e["V4"].xyz.x());
  EXPECT_GT(e["V4"].xyz.x(), e["V3"].xyz.x());
  EXPECT_NEAR(e["V6"].xyz.y(), f.utc.frame.centroids[0].x(), 2) << "mid-axillary: level with the centroid";
  EXPECT_LT(e["R"].xyz.x(), 0);
  EXPECT_GT(e["L"].xyz.x(), 0);
  EXPECT_LT(e["F"].xyz.z(), e["V6"].xyz.z());
  for (const auto& [name, p] : e) {
    EXPECT_LT((f.skin.V.row(p.surface_node).transpose() - p.xyz).norm(), 15) << name;
    EXPECT_EQ(p.node, p.surface_node) << "no parent_id map on this skin";
  }
}

TEST(Electrodes, StudyPerturbations) {
  Fixture f(true);
  const auto sites = standard_layout();
  // Keep the limb electrodes out: the chest electrodes stay inside the band for ±20% SI.
  std::vector<Site> chest(sites.begin() + 3, sites.end());
  ElectrodeOptions o;
  o.perturb = true;
  o.perturbation.steps = 2;
  const ElectrodeSets s = place_electrode_sets(f.skin, f.utc.frame, chest, o);
  ASSERT_EQ(s.perturbed.size(), 10u);
  for (const auto& p : s.perturbed) {
    for (size_t i = 0; i < chest.size(); ++i) {
      const bool moved = p.perturbation.moved.empty() || i < 4;
      const Placed& e = p.electrodes[i];
      EXPECT_NEAR(e.z, s.reference[i].z + (moved ? p.perturbation.dz : 0), 1e-6) << p.perturbation.id;
      EXPECT_NEAR(std::remainder(e.phi - s.reference[i].phi - (moved ? p.perturbation.dphi : 0), 2.0), 0, 1e-6);
      if (moved) {
        EXPECT_GT(p.displacement[i], 5) << p.perturbation.id << " " << e.name;
      } else {
        EXPECT_EQ(p.displacement[i], 0) << p.perturbation.id << " " << e.name;
      }
    }
  }
  // si+0.200 moves along SI by 0.2 of the band height: 0.2·(400 - 40) = 72 mm on the
  // straight torso wall (up to the tilt of the sloping rims' band, none here).
  EXPECT_EQ(s.perturbed[1].perturbation.id, "si+0.200");
  EXPECT_NEAR(s.perturbed[1].displacement[0], 0.2 * (f.utc.frame.h1 - f.utc.frame.h0), 1e-6);
  EXPECT_EQ(s.perturbed[9].perturbation.id, "v1v4up+0.100");
}

TEST(Electrodes, FallingOffTheTorsoIsNamed) {
  Fixture f(false);
  const SkinPlacer placer(f.skin, f.utc.frame);
  try {
    placer.place("V4", 1.3, 0.2);
    FAIL();
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("V4"), std::string::npos);
  }
  ElectrodeOptions o;
  o.perturb = true; // R at z = 0.8846 + 0.2 leaves the band
  o.perturbation.clip = false;
  try {
    place_electrode_sets(f.skin, f.utc.frame, standard_layout(), o);
    FAIL();
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("electrode R"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("si+0.200"), std::string::npos) << e.what();
  }
  // A hole where V2 goes: its ray passes through and misses.
  const Placed v2 = placer.place("V2", 0.69, 0.07);
  const auto holed = test::remove_faces(f.skin, [&](const Eigen::Vector3d& c) { return (c - v2.xyz).norm() < 25; });
  const SkinPlacer p2(holed, f.utc.frame);
  EXPECT_THROW(p2.place("V2", 0.69, 0.07), AlgorithmError);
}

// The full standard layout under the study's perturbations: R and L (z = 0.8846) leave the
// band under +20% SI and F (z = 0.1538) under -20% SI; they are placed on the highest /
// lowest closed section (z = 1 / 0) with a warning naming them, the others move in full.
TEST(Electrodes, FullLayoutPerturbationsClipToTheBand) {
  Fixture f(true);
  const auto sites = standard_layout();
  ElectrodeOptions o;
  o.perturb = true;
  o.perturbation.steps = 2;
  const ElectrodeSets s = place_electrode_sets(f.skin, f.utc.frame, sites, o);
  ASSERT_EQ(s.perturbed.size(), 10u);
  for (const auto& p : s.perturbed) {
    ASSERT_EQ(p.clipped.size(), sites.size());
    for (size_t i = 0; i < sites.size(); ++i) {
      const bool moved = p.perturbation.moved.empty() || (i >= 3 && i < 7);
      const double want = sites[i].z + (moved ? p.perturbation.dz : 0.0);
      const bool off = want < 0 || want > 1;
      EXPECT_EQ(bool(p.clipped[i]), off) << p.perturbation.id << " " << sites[i].name;
      EXPECT_NEAR(p.electrodes[i].z, std::clamp(want, 1e-3, 1.0 - 1e-3), 1e-6) << p.perturbation.id << " " << sites[i].name;
      const std::string name = "electrode " + sites[i].name + " ";
      const bool warned = std::any_of(p.warnings.begin(), p.warnings.end(),
                                      [&](const std::string& w) { return w.rfind(name, 0) == 0; });
      EXPECT_EQ(warned, off) << p.perturbation.id << " " << sites[i].name;
    }
  }
  // si+0.200 clips R and L only; si-0.200 clips F only; circ moves clip nothing.
  EXPECT_EQ(s.perturbed[1].warnings.size(), 2u);
  EXPECT_EQ(s.perturbed[3].warnings.size(), 1u);
  EXPECT_TRUE(s.perturbed[5].warnings.empty());
}

TEST(Electrodes, GridCoversTheBand) {
  Fixture f(true);
  const SkinPlacer placer(f.skin, f.utc.frame);
  const auto g = surface_grid(placer, 8);
  ASSERT_EQ(g.size(), 8u * 16u);
  EXPECT_NEAR(g[0].z, 0.5 / 8, 1e-6);
  EXPECT_NEAR(g[0].phi, -1, 1e-6);
  EXPECT_NEAR(g[16 * 7 + 8].phi, 0, 1e-6);
  EXPECT_THROW(surface_grid(placer, 0), UsageError);
}

TEST(Electrodes, LayoutFilesAndUnknownNames) {
  Fixture f(false);
  write_text("layout_ok.json", R"({"units": "none", "electrodes": [
      {"name": "V1", "utc": {"z": 0.5, "phi": -0.1}},
      {"name": "V2", "xyz": [50, 120, 250]}]})");
  const auto l = read_layout("layout_ok.json", f.skin, f.utc.frame);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].z, 0.5);
  EXPECT_NEAR(l[1].z, (250 - f.utc.frame.h0) / (f.utc.frame.h1 - f.utc.frame.h0), 1e-12);
  EXPECT_GT(l[1].phi, 0);
  write_text("layout_bad.json", R"({"electrodes": [{"name": "V13", "utc": {"z": 0.5, "phi": 0}}]})");
  try {
    read_layout("layout_bad.json", f.skin, f.utc.frame);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("V13"), std::string::npos) << e.what();
  }
  // .pts (µm) with the 9 standard electrodes placed by the standard layout round-trips.
  const SkinPlacer placer(f.skin, f.utc.frame);
  std::string pts = "9\n";
  for (const auto& s : standard_layout()) {
    const Eigen::Vector3d p = placer.place(s.name, s.z, s.phi).xyz * 1000;
    pts += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  }
  write_text("layout.pts", pts);
  const auto lp = read_layout("layout.pts", f.skin, f.utc.frame);
  for (size_t i = 0; i < lp.size(); ++i) {
    EXPECT_EQ(lp[i].name, standard_layout()[i].name);
    EXPECT_NEAR(lp[i].z, standard_layout()[i].z, 1e-6);
  }
  write_text("layout_short.pts", "2\n0 0 0\n1 1 1\n");
  EXPECT_THROW(read_layout("layout_short.pts", f.skin, f.utc.frame), FormatError);
}

// The .vtx the electrodes verb writes is a layout: read back, each electrode is at its
// node (the model node through "parent_id" when the skin keeps that map, else the skin
// point), on tilted and untilted torsos and under random id maps.
TEST(Electrodes, WrittenVtxIsALayout) {
  std::mt19937 rng(7);
  for (const bool tilted : {false, true})
    for (const bool mapped : {false, true}) {
      Fixture f(tilted);
      if (mapped) {
        std::vector<int> ids(size_t(f.skin.V.rows()));
        for (size_t i = 0; i < ids.size(); ++i) ids[i] = int(i) * 3 + 1000;
        std::shuffle(ids.begin(), ids.end(), rng);
        DataArray parent(f.skin.V.rows(), 1);
        for (Eigen::Index i = 0; i < parent.rows(); ++i) parent(i, 0) = ids[size_t(i)];
        f.skin.point_data["parent_id"] = parent;
      }
      const ElectrodeSets sets = place_electrode_sets(f.skin, f.utc.frame, standard_layout(), {});
      ElectrodeOutputs out;
      out.vtx = "layout_written.vtx";
      write_electrode_sets(sets, out);
      const auto sites = read_layout(out.vtx, f.skin, f.utc.frame);
      ASSERT_EQ(sites.size(), sets.reference.size());
      for (size_t i = 0; i < sites.size(); ++i) {
        const Placed& e = sets.reference[i];
        EXPECT_EQ(e.node, mapped ? long(f.skin.point_data["parent_id"](e.surface_node, 0)) : long(e.surface_node));
        const Eigen::Vector2d u = utc_of_point(f.utc.frame, f.skin.V.row(e.surface_node).transpose());
        EXPECT_EQ(sites[i].name, e.name);
        EXPECT_EQ(sites[i].z, u.x()) << e.name;
        EXPECT_EQ(sites[i].phi, u.y()) << e.name;
      }
    }
}

// Every malformed .vtx/.pts layout is refused naming the file; a spec of another kind is
// a usage error.
TEST(Electrodes, MalformedPointLayoutsAreRefused) {
  Fixture f(false);
  std::string ids;
  for (int i = 0; i < 9; ++i) ids += std::to_string(i * 10) + "\n";
  std::string pts;
  for (int i = 0; i < 9; ++i) pts += "1000 2000 " + std::to_string(3000 + i) + "\n";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"no_domain.vtx", "9\n" + ids},                        // the intra/extra line is required
      {"bad_domain.vtx", "9\nmiddle\n" + ids},
      {"off_skin.vtx", "9\nextra\n" + ids.substr(0, ids.rfind("80")) + std::to_string(f.skin.V.rows()) + "\n"},
      {"negative.vtx", "9\nextra\n-1\n" + ids.substr(2)},
      {"trailing.vtx", "9\nextra\n" + ids + "7\n"},
      {"eight.vtx", "8\nextra\n" + ids.substr(0, ids.rfind("80"))},
      {"nan.pts", "9\n" + pts.substr(0, pts.rfind("1000")) + "nan 0 0\n"},
      {"word.pts", "9\nx 0 0\n" + pts.substr(pts.find('\n') + 1)},
      {"trailing.pts", "9\n" + pts + "1 2 3\n"},
  };
  for (const auto& [name, text] : bad) {
    write_text(name, text);
    try {
      read_layout(name, f.skin, f.utc.frame);
      ADD_FAILURE() << name << " was accepted";
    } catch (const FormatError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(name, 0), 0u) << e.what();
    }
  }
  write_text("good.vtx", "9\nextra\n" + ids);
  EXPECT_EQ(read_layout("good.vtx", f.skin, f.utc.frame).size(), 9u);
  for (const std::string spec : {"layout.txt", "layout", "standard.vtk"}) {
    EXPECT_FALSE(is_layout_spec(spec)) << spec;
    EXPECT_THROW(read_layout(spec, f.skin, f.utc.frame), UsageError) << spec;
  }
  for (const std::string spec : {"standard", "a.json", "a.vtx", "a.pts"}) EXPECT_TRUE(is_layout_spec(spec)) << spec;
}

// A malformed JSON layout or frame is refused naming the file and the key path.
TEST(Electrodes, JsonErrorsNameTheKey) {
  Fixture f(false);
  const std::vector<std::pair<std::string, std::string>> layouts = {
      {R"({"electrodes": [{"utc": {"z": 0.5, "phi": 0}}]})", "electrodes[0].name"},
      {R"({"electrodes": [{"name": "V1", "utc": {"z": 0.5, "phi": 0}}, {"name": "V2", "utc": {"z": "a", "phi": 0}}]})",
       "electrodes[1].utc.z"},
      {R"({"electrodes": [{"name": "V1", "xyz": [1, 2]}]})", "electrodes[0].xyz"},
      {R"({"electrodes": [{"name": "V1"}]})", "electrodes[0]"},
      {R"({"units": "mm"})", "electrodes"}};
  for (const auto& [text, key] : layouts) {
    write_text("layout_key.json", text);
    try {
      read_layout("layout_key.json", f.skin, f.utc.frame);
      ADD_FAILURE() << text << " was accepted";
    } catch (const FormatError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("layout_key.json: " + key + ":", 0), 0u) << e.what();
    }
  }
  write_utc_frame("frame_key.json", f.utc.frame);
  const nlohmann::json good = read_json("frame_key.json");
  const std::vector<std::pair<std::string, std::function<void(nlohmann::json&)>>> frames = {
      {"si", [](nlohmann::json& j) { j["si"] = {0, 1}; }},
      {"sections.height_mm[1]", [](nlohmann::json& j) { j["sections"]["height_mm"][1] = "x"; }},
      {"h0_mm", [](nlohmann::json& j) { j.erase("h0_mm"); }}};
  for (const auto& [key, edit] : frames) {
    nlohmann::json j = good;
    edit(j);
    write_text("frame_key.json", j.dump());
    try {
      read_utc_frame("frame_key.json");
      ADD_FAILURE() << key << " was accepted";
    } catch (const FormatError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("frame_key.json: " + key + ":", 0), 0u) << e.what();
    }
  }
}

TEST(Electrodes, FrameSidecarRoundTrip) {
  Fixture f(true);
  write_utc_frame("frame.json", f.utc.frame);
  const UtcFrame g = read_utc_frame("frame.json");
  const Eigen::Vector3d p = f.skin.V.row(777);
  EXPECT_EQ(utc_of_point(g, p), utc_of_point(f.utc.frame, p));
  EXPECT_EQ(frame_path_for("out/utc.vtp"), "out/utc.json");
  write_text("frame_bad.json", R"({"si": [0, 0, 1]})");
  EXPECT_THROW(read_utc_frame("frame_bad.json"), FormatError);
}
