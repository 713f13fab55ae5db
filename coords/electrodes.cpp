#include "coords/electrodes.h"

#include "core/errors.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ecgtwin::coords {

std::vector<Site> standard_layout() {
  // Derivation in docs/coords.md ("Standard layout"): the landmark rules of the project's
  // reference adult torso (docs/anatomy.md: 52 cm tall, 33 × 23 cm sections; 4th / 5th
  // intercostal spaces 100 / 75 mm above its mid-height, sternal border 20 mm, MCL at half
  // the half-width, ...) converted analytically to (z, phi).
  const Site v2{"V2", 0.6923, 0.0552}, v4{"V4", 0.6442, 0.2202};
  return {{"R", 0.8846, -0.2756},
          {"L", 0.8846, 0.2756},
          {"F", 0.1538, 0.2424},
          {"V1", 0.6923, -0.0552},
          v2,
          {"V3", (v2.z + v4.z) / 2, (v2.phi + v4.phi) / 2},
          v4,
          {"V5", 0.6442, 1.0 / 3},
          {"V6", 0.6442, 0.5}};
}

const std::vector<std::string>& known_electrode_names() {
  static const std::vector<std::string> names = {"R",  "L",  "F",  "N",   "V1",  "V2",  "V3",
                                                 "V4", "V5", "V6", "V7",  "V8",  "V9",  "V3R",
                                                 "V4R", "V5R", "V6R"};
  return names;
}

bool is_known_electrode(const std::string& name) {
  const auto& n = known_electrode_names();
  return std::find(n.begin(), n.end(), name) != n.end();
}

SkinPlacer::SkinPlacer(const SurfaceMesh& skin, const UtcFrame& frame)
    : skin_(skin), frame_(frame), scene_(skin.V, skin.F), nearest_(skin.V) {
  const auto it = skin.point_data.find("parent_id");
  if (it != skin.point_data.end() && it->second.rows() == skin.V.rows() && it->second.cols() == 1)
    parent_ = &it->second;
}

Placed SkinPlacer::place(const std::string& name, double z, double phi) const {
  auto at = [&] {
    std::ostringstream s;
    s << "electrode " << name << " at z = " << z << ", phi = " << phi;
    return s.str();
  };
  if (!(z >= 0 && z <= 1))
    throw AlgorithmError(at() + " falls off the torso (z outside [0, 1])");
  const double ph = wrap_phi(phi);
  const Eigen::Vector3d o = axis_point(frame_, z), d = phi_direction(frame_, ph);
  const auto hit = scene_.outermost(o, d);
  if (!hit) throw AlgorithmError(at() + " falls off the torso (its ray misses the skin)");
  Placed p;
  p.name = name;
  p.xyz = hit->point;
  p.surface_node = nearest_.nearest(p.xyz);
  p.node = parent_ ? long(std::llround((*parent_)(p.surface_node, 0))) : p.surface_node;
  const Eigen::Vector2d u = utc_of_point(frame_, p.xyz);
  p.z = u.x();
  p.phi = u.y();
  return p;
}

std::vector<Placed> surface_grid(const SkinPlacer& placer, int n) {
  if (n < 1) throw UsageError("surface grid: N must be at least 1");
  std::vector<Placed> out;
  out.reserve(size_t(n) * size_t(2 * n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j)
      out.push_back(placer.place("g" + std::to_string(i) + "_" + std::to_string(j),
                                 (i + 0.5) / n, -1.0 + double(j) / n));
  return out;
}

} // namespace ecgtwin::coords
