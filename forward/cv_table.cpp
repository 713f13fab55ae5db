#include "forward/cv_table.h"
#include "core/json_file.h"

#include "core/atomic_file.h"
#include "core/errors.h"

#include <nlohmann/json.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <map>
#include <string>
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

namespace {

/// The metric of tet t, whose tissue has velocities v, into row t of m; or the reason it
/// has none (FormatError text, "" when written).
std::string fill_metric(const TetMesh& mesh, long t, const Velocities& v, const std::string& tissue, TetMetrics& m) {
  if (v.isotropic()) {
    const double w = 1 / (v.fibre * v.fibre);
    m.row(t) << w, 0, 0, w, 0, w;
    return "";
  }
  if (mesh.fibre.rows() != mesh.T.rows())
    return "no fibres (cell data 'fibre') but tissue '" + tissue + "' is anisotropic; give fibres or isotropic velocities";
  const Eigen::Vector3d f = mesh.fibre.row(t).transpose();
  if (!f.allFinite() || !(f.norm() > 0)) return "tet " + std::to_string(t) + ": fibre is zero or not finite";
  if (v.sheet == v.normal) { // transversely isotropic: no sheet needed
    const Eigen::Vector3d a = f.normalized();
    const Eigen::Matrix3d M = (1 / (v.sheet * v.sheet)) * Eigen::Matrix3d::Identity() +
                              (1 / (v.fibre * v.fibre) - 1 / (v.sheet * v.sheet)) * a * a.transpose();
    m.row(t) << M(0, 0), M(0, 1), M(0, 2), M(1, 1), M(1, 2), M(2, 2);
    return "";
  }
  if (mesh.sheet.rows() != mesh.T.rows())
    return "no sheets (cell data 'sheet') but tissue '" + tissue + "' has different sheet and normal velocities";
  const Eigen::Vector3d s = mesh.sheet.row(t).transpose();
  const Eigen::Vector3d s_perp = s - s.dot(f.normalized()) * f.normalized();
  if (!s.allFinite() || !(s_perp.norm() > 1e-6 * s.norm()))
    return "tet " + std::to_string(t) + ": sheet is zero, not finite or parallel to the fibre";
  m.row(t) = metric_from_velocities(f, s, v.fibre, v.sheet, v.normal);
  return "";
}

} // namespace

TetMetrics tet_metrics(const TetMesh& mesh, const TagTable& tags, const CvTable& cv,
                       const std::string& mesh_name) {
  const long nt = mesh.T.rows();
  struct Tissue {
    const Velocities* v;
    std::string name;
  };
  std::map<int, Tissue> by_tag;
  for (const auto& [name, v] : cv.tissues)
    for (int tag : tags.of(name)) by_tag[tag] = {&v, tags.name_of(tag)};
  TetMetrics m(nt, 6);
  // Tets are independent: in parallel; the first bad tet (in tet order) is reported, as a
  // serial loop would.
  std::atomic<long> active{0}, first_bad{nt};
  tbb::parallel_for(tbb::blocked_range<long>(0, nt, 4096), [&](const tbb::blocked_range<long>& r) {
    long here = 0;
    for (long t = r.begin(); t < r.end(); ++t) {
      const auto it = by_tag.find(mesh.tag[t]);
      if (it == by_tag.end()) {
        m.row(t).setConstant(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      ++here;
      if (!fill_metric(mesh, t, *it->second.v, it->second.name, m).empty())
        for (long b = first_bad.load(); t < b && !first_bad.compare_exchange_weak(b, t);) {
        }
    }
    active += here;
  });
  if (first_bad < nt) {
    const Tissue& tissue = by_tag.at(mesh.tag[first_bad]);
    throw FormatError(mesh_name, fill_metric(mesh, first_bad, *tissue.v, tissue.name, m));
  }
  if (active == 0)
    throw AlgorithmError(mesh_name + ": no tet belongs to a tissue with a conduction velocity (cv table: " +
                         std::to_string(cv.tissues.size()) + " tissues); check the tag table against the CV table");
  return m;
}

} // namespace ecgtwin::forward
