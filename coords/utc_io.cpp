#include "coords/utc_io.h"
#include "geometry/json_file.h"

#include "geometry/atomic_file.h"
#include "geometry/errors.h"

#include <cmath>

namespace ecgtwin::coords {

namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

Eigen::Vector3d vec_of(const json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3)
    throw FormatError(where, "\"" + key + "\" must be an array of 3 numbers");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    if (!j[key][size_t(k)].is_number()) throw FormatError(where, "\"" + key + "\" must hold numbers");
    v[k] = j[key][size_t(k)].get<double>();
  }
  return v;
}

double num_of(const json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number()) throw FormatError(where, "\"" + key + "\" must be a number");
  return j[key].get<double>();
}

std::vector<double> list_of(const json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_array()) throw FormatError(where, "\"sections." + key + "\" must be an array");
  std::vector<double> out;
  for (const auto& x : j[key]) {
    if (!x.is_number()) throw FormatError(where, "\"sections." + key + "\" must hold numbers");
    out.push_back(x.get<double>());
  }
  return out;
}

} // namespace

json frame_to_json(const UtcFrame& f) {
  json s;
  std::vector<double> ca, cl;
  for (const auto& c : f.centroids) {
    ca.push_back(c.x());
    cl.push_back(c.y());
  }
  s["height_mm"] = f.heights;
  s["centroid_anterior_mm"] = ca;
  s["centroid_left_mm"] = cl;
  json j;
  j["units"] = {{"length", "mm"},
                {"z", "1: fraction of the height between the lowest (0) and highest (1) closed section"},
                {"phi", "1: angle around SI / 180 degrees, 0 anterior, +0.5 left, -1 posterior"}};
  j["si"] = vec(f.si);
  j["anterior"] = vec(f.anterior);
  j["left"] = vec(f.left);
  j["h0_mm"] = f.h0;
  j["h1_mm"] = f.h1;
  j["sections"] = s;
  j["axis_bottom"] = vec(axis_point(f, 0));
  j["axis_top"] = vec(axis_point(f, 1));
  return j;
}

UtcFrame frame_from_json(const json& j, const std::string& where) {
  if (!j.is_object()) throw FormatError(where, "a UTC frame must be a JSON object");
  const JsonNode root(where, j);
  root.require_object({"units", "si", "anterior", "left", "h0_mm", "h1_mm", "sections", "axis_bottom",
                       "axis_top", "source", "skin", "skin_points", "skin_triangles"});
  root.at("sections").require_object({"height_mm", "centroid_anterior_mm", "centroid_left_mm"});
  if (root.has("units")) root.at("units").require_text();
  UtcFrame f;
  f.si = vec_of(j, "si", where);
  f.anterior = vec_of(j, "anterior", where);
  f.left = vec_of(j, "left", where);
  const bool unit = std::abs(f.si.norm() - 1) < 1e-9 && std::abs(f.anterior.norm() - 1) < 1e-9 &&
                    (f.left - f.anterior.cross(f.si)).norm() < 1e-9;
  if (!unit) throw FormatError(where, "si, anterior, left must be orthonormal with left = anterior x si");
  f.h0 = num_of(j, "h0_mm", where);
  f.h1 = num_of(j, "h1_mm", where);
  if (!(f.h1 > f.h0)) throw FormatError(where, "h1_mm must be greater than h0_mm");
  if (!j.contains("sections") || !j["sections"].is_object())
    throw FormatError(where, "\"sections\" must be an object");
  const json& s = j["sections"];
  f.heights = list_of(s, "height_mm", where);
  const auto ca = list_of(s, "centroid_anterior_mm", where), cl = list_of(s, "centroid_left_mm", where);
  if (f.heights.size() < 2 || ca.size() != f.heights.size() || cl.size() != f.heights.size())
    throw FormatError(where, "\"sections\" needs at least 2 heights and one centroid per height");
  for (size_t i = 0; i < ca.size(); ++i) {
    if (i > 0 && !(f.heights[i] > f.heights[i - 1]))
      throw FormatError(where, "\"sections.height_mm\" must increase");
    f.centroids.emplace_back(ca[i], cl[i]);
  }
  return f;
}

void write_utc_frame(const std::string& path, const UtcFrame& frame, const nlohmann::json& extra) {
  json j = frame_to_json(frame);
  for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = it.value();
  write_atomically(path, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
}

UtcFrame read_utc_frame(const std::string& path) {
  json j = read_json(path);
  return frame_from_json(j, path);
}

std::string frame_path_for(const std::string& surface_path) {
  const auto slash = surface_path.find_last_of('/');
  const auto dot = surface_path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return surface_path + ".json";
  return surface_path.substr(0, dot) + ".json";
}

} // namespace ecgtwin::coords
