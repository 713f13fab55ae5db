// The standard layout on the sample anatomy (meshes/tiny.vtu, by `ecgtwin anatomy`):
// every electrode lands within 1 cm of the anatomical target the generator wrote in
// meshes/tiny_landmarks.json. Skipped while the sample anatomy is absent.
#include "coords/electrodes.h"
#include "coords/skin.h"
#include "core/atomic_file.h"
#include "io/read_mesh.h"

#include <filesystem>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace ecgtwin;

TEST(Landmarks, StandardElectrodesWithinOneCentimetreOfTheTargets) {
  const std::string dir = std::string(ECGTWIN_SOURCE_DIR) + "/meshes/";
  if (!std::filesystem::exists(dir + "tiny.vtu") || !std::filesystem::exists(dir + "tiny_landmarks.json"))
    GTEST_SKIP() << "meshes/tiny.vtu and tiny_landmarks.json not present";
  const TetMesh m = read_mesh(dir + "tiny.vtu");
  const SurfaceMesh skin = coords::skin_of(m, default_tag_table());
  const coords::Utc u = coords::compute_utc(skin);
  const coords::SkinPlacer placer(skin, u.frame);
  const auto targets = nlohmann::json::parse(read_file(dir + "tiny_landmarks.json"))["electrodes"];
  int found = 0;
  for (const auto& s : coords::standard_layout()) {
    const coords::Placed e = placer.place(s.name, s.z, s.phi);
    for (const auto& t : targets)
      if (t["name"] == s.name) {
        const Eigen::Vector3d x(t["xyz"][0].get<double>(), t["xyz"][1].get<double>(), t["xyz"][2].get<double>());
        EXPECT_LT((e.xyz - x).norm(), 10.0) << s.name << " lands at " << e.xyz.transpose();
        ++found;
      }
  }
  EXPECT_EQ(found, 9);
}
