#include "forward/cv_table.h"
#include "core/json_file.h"

#include "core/atomic_file.h"
#include "core/errors.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

namespace ecgtwin::forward {

CvTable default_cv_table() {
  CvTable t;
  t.tissues["myocardium"] = {0.6, 0.4, 0.2};
  t.tissues["endocardium"] = {2.0, 1.0, 0.5};
  return t;
}

CvTable read_cv_table(const std::string& path, const std::vector<std::string>& known, CvTable t) {
  const nlohmann::json j = read_json(path);
  const JsonNode root(path, j);
  root.require_object({"units", "tissues"});
  if (root.has("units")) root.at("units").choice({"m/s", "mm/ms"});
  std::vector<std::string> names = known;
  for (const auto& [name, v] : t.tissues) names.push_back(name);
  const JsonNode tissues = root.at("tissues");
  tissues.require_object(names);
  for (const auto& [name, v] : tissues.members()) {
    if (v.value().is_null()) { // explicitly passive
      t.tissues.erase(name);
      continue;
    }
    v.require_object({"fibre", "sheet", "normal"});
    Velocities vel;
    double* field[3] = {&vel.fibre, &vel.sheet, &vel.normal};
    const char* key[3] = {"fibre", "sheet", "normal"};
    for (int k = 0; k < 3; ++k) *field[k] = v.at(key[k]).number(0, 1e3, true); // m/s; 1 km/s is no tissue
    t.tissues[name] = vel;
  }
  return t;
}

void write_cv_table(const std::string& path, const CvTable& table) {
  nlohmann::json j;
  j["units"] = "m/s";
  j["tissues"] = nlohmann::json::object();
  for (const auto& [name, v] : table.tissues)
    j["tissues"][name] = {{"fibre", v.fibre}, {"sheet", v.sheet}, {"normal", v.normal}};
  write_atomically(path, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
}

TetMetrics tet_metrics(const TetMesh& mesh, const TagTable& tags, const CvTable& cv,
                       const std::string& mesh_name) {
  const long nt = mesh.T.rows();
  std::map<int, const Velocities*> by_tag;
  for (const auto& [name, v] : cv.tissues)
    for (int tag : tags.of(name)) by_tag[tag] = &v;
  const bool fibres = mesh.fibre.rows() == nt, sheets = mesh.sheet.rows() == nt;
  TetMetrics m(nt, 6);
  long active = 0;
  for (long t = 0; t < nt; ++t) {
    const auto it = by_tag.find(mesh.tag[t]);
    if (it == by_tag.end()) {
      m.row(t).setConstant(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    ++active;
    const Velocities& v = *it->second;
    const std::string tissue = tags.name_of(mesh.tag[t]);
    if (v.isotropic()) {
      const double w = 1 / (v.fibre * v.fibre);
      m.row(t) << w, 0, 0, w, 0, w;
      continue;
    }
    if (!fibres)
      throw FormatError(mesh_name, "no fibres (cell data 'fibre') but tissue '" + tissue +
                                       "' is anisotropic; give fibres or isotropic velocities");
    const Eigen::Vector3d f = mesh.fibre.row(t).transpose();
    if (!f.allFinite() || !(f.norm() > 0))
      throw FormatError(mesh_name, "tet " + std::to_string(t) + ": fibre is zero or not finite");
    if (v.sheet == v.normal) { // transversely isotropic: no sheet needed
      const Eigen::Vector3d a = f.normalized();
      const Eigen::Matrix3d M = (1 / (v.sheet * v.sheet)) * Eigen::Matrix3d::Identity() +
                                (1 / (v.fibre * v.fibre) - 1 / (v.sheet * v.sheet)) * a * a.transpose();
      m.row(t) << M(0, 0), M(0, 1), M(0, 2), M(1, 1), M(1, 2), M(2, 2);
      continue;
    }
    if (!sheets)
      throw FormatError(mesh_name, "no sheets (cell data 'sheet') but tissue '" + tissue +
                                       "' has different sheet and normal velocities");
    const Eigen::Vector3d s = mesh.sheet.row(t).transpose();
    const Eigen::Vector3d s_perp = s - s.dot(f.normalized()) * f.normalized();
    if (!s.allFinite() || !(s_perp.norm() > 1e-6 * s.norm()))
      throw FormatError(mesh_name, "tet " + std::to_string(t) + ": sheet is zero, not finite or parallel to the fibre");
    m.row(t) = metric_from_velocities(f, s, v.fibre, v.sheet, v.normal);
  }
  if (active == 0)
    throw AlgorithmError(mesh_name + ": no tet belongs to a tissue with a conduction velocity (cv table: " +
                         std::to_string(cv.tissues.size()) + " tissues); check the tag table against the CV table");
  return m;
}

} // namespace ecgtwin::forward
