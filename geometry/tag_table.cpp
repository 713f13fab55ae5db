#include "geometry/tag_table.h"
#include "core/json_file.h"

#include "core/atomic_file.h"
#include "core/errors.h"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace ecgtwin {

std::vector<int> TagTable::of(const std::string& name) const {
  const auto it = tags.find(name);
  return it == tags.end() ? std::vector<int>{} : it->second;
}

std::vector<int> TagTable::of(const std::vector<std::string>& names) const {
  std::vector<int> out;
  for (const auto& n : names) {
    const auto t = of(n);
    out.insert(out.end(), t.begin(), t.end());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string TagTable::name_of(int tag) const {
  for (const auto& [name, list] : tags)
    if (std::find(list.begin(), list.end(), tag) != list.end()) return name;
  return "";
}

TagTable default_tag_table() {
  TagTable t;
  namespace d = default_tag;
  t.tags = {{"myocardium", {d::myocardium}}, {"lv_blood", {d::lv_blood}}, {"rv_blood", {d::rv_blood}},
            {"atria", {d::atria}},           {"la_blood", {d::la_blood}}, {"ra_blood", {d::ra_blood}},
            {"lungs", {d::lungs}},           {"liver", {d::liver}},       {"bone", {d::bone}},
            {"fat", {d::fat}},               {"skin", {d::skin}},         {"torso", {d::torso}},
            {"halo", {d::halo}},             {"endocardium", {d::endocardium}}};
  return t;
}

std::vector<std::string> heart_tissues() {
  return {"myocardium", "endocardium", "atria", "lv_blood", "rv_blood", "la_blood", "ra_blood"};
}

TagTable read_tag_table(const std::string& path) {
  const nlohmann::json j = read_json(path);
  const JsonNode root(path, j);
  root.require_object();
  TagTable t;
  std::map<int, std::string> owner; // a tag of two tissues would make name_of ambiguous
  for (const auto& [key, value] : root.members()) {
    if (key == "units") {
      value.choice({"none"});
      continue;
    }
    std::vector<int> list;
    const std::string tissue = key; // a structured binding cannot be captured (C++17)
    auto take = [&](const JsonNode& v) {
      const int tag = int(v.integer(0, 1 << 30));
      const auto [it, fresh] = owner.emplace(tag, tissue);
      if (!fresh && it->second != tissue) v.fail("tag " + std::to_string(tag) + " is also tissue '" + it->second + "'");
      list.push_back(tag);
    };
    if (value.value().is_array()) {
      for (const auto& v : value.elements()) take(v);
    } else if (value.value().is_number_integer()) {
      take(value);
    } else {
      value.fail("expected a tag number or a list of tag numbers");
    }
    t.tags[tissue] = list;
  }
  return t;
}

void write_tag_table(const std::string& path, const TagTable& table) {
  nlohmann::json j;
  j["units"] = "none";
  for (const auto& [name, list] : table.tags) j[name] = list;
  write_atomically(path, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
}

} // namespace ecgtwin
