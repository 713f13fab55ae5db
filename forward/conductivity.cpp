#include "forward/conductivity.h"
#include "core/json_file.h"

#include "core/atomic_file.h"
#include "core/errors.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <unordered_map>

namespace ecgtwin::forward {
namespace {

bool is_heart_muscle(const std::string& name) { return name == "myocardium" || name == "endocardium"; }

} // namespace

Conductivities conductivity_table(const std::string& name) {
  Conductivities c;
  if (name == "study-a") {
    c.tissue = {{"lv_blood", 0.66}, {"rv_blood", 0.66}, {"la_blood", 0.66}, {"ra_blood", 0.66},
                {"lungs", 0.06},    {"torso", 0.25},    {"halo", 0.25}};
  } else if (name == "study-b") {
    c.tissue = {{"lv_blood", 0.7}, {"rv_blood", 0.7}, {"la_blood", 0.7}, {"ra_blood", 0.7},
                {"lungs", 0.0389}, {"torso", 0.22},   {"halo", 0.22}};
  } else {
    throw UsageError("unknown conductivity table '" + name + "' (use study-a or study-b)");
  }
  c.tissue["bone"] = 0.006;
  c.tissue["liver"] = 0.35;
  c.tissue["fat"] = 0.037;
  c.tissue["skin"] = 0.01;
  c.tissue["atria"] = 0.0537;
  return c;
}

Conductivities read_conductivities(const std::string& path, Conductivities c,
                                   const std::vector<std::string>& known) {
  const nlohmann::json j = read_json(path);
  const JsonNode root(path, j);
  root.require_object({"units", "tissues", "heart"});
  if (root.has("units")) root.at("units").choice({"S/m"});
  const double huge = 1e6; // S/m; copper is 6e7, no tissue is above 10
  if (root.has("tissues")) {
    std::vector<std::string> names = known;
    for (const auto& [name, value] : c.tissue) names.push_back(name);
    names.erase(std::remove_if(names.begin(), names.end(), is_heart_muscle), names.end());
    const JsonNode tissues = root.at("tissues");
    tissues.require_object(names);
    for (const auto& [name, v] : tissues.members()) c.tissue[name] = v.number(0, huge, true);
  }
  if (root.has("heart")) {
    const JsonNode h = root.at("heart");
    h.require_object({"intra_long", "intra_trans", "extra_long", "extra_trans"});
    double* field[4] = {&c.intra_long, &c.intra_trans, &c.extra_long, &c.extra_trans};
    const char* key[4] = {"intra_long", "intra_trans", "extra_long", "extra_trans"};
    for (int k = 0; k < 4; ++k)
      if (h.has(key[k])) *field[k] = h.at(key[k]).number(0, huge, true);
  }
  return c;
}

void write_conductivities(const std::string& path, const Conductivities& c) {
  nlohmann::json j;
  j["units"] = "S/m";
  j["tissues"] = c.tissue;
  j["heart"] = {{"intra_long", c.intra_long}, {"intra_trans", c.intra_trans},
                {"extra_long", c.extra_long}, {"extra_trans", c.extra_trans}};
  write_atomically(path, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
}

void remove_tissues(Conductivities& c, const std::vector<std::string>& names) {
  const auto torso = c.tissue.find("torso");
  if (torso == c.tissue.end()) throw UsageError("no torso conductivity to give removed tissues");
  for (const auto& n : names) {
    if (is_heart_muscle(n)) throw UsageError("cannot remove the heart muscle '" + n + "'");
    // A name without a conductivity (a misspelling, or a group such as "blood") would
    // otherwise remove nothing and the lead field would silently be the reference's.
    const auto it = c.tissue.find(n);
    if (it == c.tissue.end()) {
      std::string known;
      for (const auto& [name, value] : c.tissue) known += (known.empty() ? "" : ", ") + name;
      throw UsageError("cannot remove tissue '" + n + "': it has no conductivity (tissues: " + known + ")");
    }
    it->second = torso->second;
  }
}

Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>
conductivity_tensors(const TetMesh& mesh, const TagTable& tags, const Conductivities& c,
                     HeartPart part) {
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> S;
  fill_conductivity_tensors(mesh, tags, c, part, S);
  return S;
}

void fill_conductivity_tensors(const TetMesh& mesh, const TagTable& tags, const Conductivities& c, HeartPart part,
                               Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>& S) {
  // Resolve each distinct tag once.
  struct Kind { bool heart; double iso; };
  std::unordered_map<int, Kind> kinds;
  for (Eigen::Index t = 0; t < mesh.tag.size(); ++t) {
    const int tag = mesh.tag[t];
    if (kinds.count(tag)) continue;
    const std::string name = tags.name_of(tag);
    if (name.empty()) throw AlgorithmError("tag " + std::to_string(tag) + " (tet " + std::to_string(t) +
                                           ") has no tissue in the tag table");
    if (is_heart_muscle(name)) {
      kinds[tag] = {true, 0.0};
    } else {
      const auto it = c.tissue.find(name);
      if (it == c.tissue.end())
        throw AlgorithmError("tissue '" + name + "' (tag " + std::to_string(tag) + ") has no conductivity");
      kinds[tag] = {false, it->second};
    }
  }
  S.resize(mesh.T.rows(), 9);
  const double il = c.intra_long, it = c.intra_trans;
  const double el = part == HeartPart::bulk ? c.extra_long : 0.0;
  const double et = part == HeartPart::bulk ? c.extra_trans : 0.0;
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t) {
    const Kind k = kinds[mesh.tag[t]];
    Eigen::Matrix3d s;
    if (k.heart) {
      if (mesh.fibre.rows() != mesh.T.rows())
        throw FormatError("mesh", "heart tets need fibres for anisotropic conductivity");
      Eigen::Vector3d f = mesh.fibre.row(t).transpose();
      const double n = f.norm();
      if (!(n > 0) || !f.allFinite()) throw FormatError("model", "tet " + std::to_string(t) + ": fibre is zero or not finite");
      f /= n;
      s = (it + et) * Eigen::Matrix3d::Identity() + ((il + el) - (it + et)) * f * f.transpose();
    } else {
      s = (part == HeartPart::bulk ? k.iso : 0.0) * Eigen::Matrix3d::Identity();
    }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) S(t, 3 * a + b) = s(a, b);
  }
}

} // namespace ecgtwin::forward
