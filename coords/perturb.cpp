#include "coords/perturb.h"

#include "core/errors.h"

#include <algorithm>
#include <cstdio>

namespace ecgtwin::coords {

namespace {

std::string label(const char* what, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s%+.3f", what, v);
  return buf;
}

} // namespace

std::vector<Perturbation> study_perturbations(const PerturbOptions& o) {
  if (o.steps < 1) throw UsageError("perturbations: the steps per direction must be at least 1, got " + std::to_string(o.steps));
  for (const auto& name : o.only)
    if (!is_known_electrode(name)) throw UsageError("perturbations: unknown electrode name \"" + name + "\"");
  std::vector<Perturbation> out;
  const int n = o.steps;
  for (int sign : {+1, -1})
    for (int k = 1; k <= n; ++k) {
      const double dz = sign * o.si * k / n;
      out.push_back({label("si", dz), dz, 0, {}});
    }
  for (int sign : {+1, -1})
    for (int k = 1; k <= n; ++k) {
      const double dp = sign * o.circ * k / n;
      out.push_back({label("circ", dp), 0, dp, {}});
    }
  for (int k = 1; k <= n; ++k) {
    const double dz = o.v1v4_up * k / n;
    out.push_back({label("v1v4up", dz), dz, 0, {"V1", "V2", "V3", "V4"}});
  }
  return out;
}

PerturbedSet perturb(const SkinPlacer& placer, const std::vector<Site>& sites,
                     const std::vector<Placed>& reference, const Perturbation& p,
                     const std::vector<std::string>& only, bool clip, double margin) {
  PerturbedSet s;
  s.perturbation = p;
  for (size_t i = 0; i < sites.size(); ++i) {
    const Site& e = sites[i];
    const bool moves = (p.moved.empty() ||
                        std::find(p.moved.begin(), p.moved.end(), e.name) != p.moved.end()) &&
                       (only.empty() || std::find(only.begin(), only.end(), e.name) != only.end());
    double z = e.z + (moves ? p.dz : 0.0);
    const bool clamp = moves && clip && (z < 0 || z > 1);
    if (clamp) {
      const double to = z < 0 ? margin : 1.0 - margin;
      char buf[200];
      std::snprintf(buf, sizeof buf, "electrode %s under perturbation %s: z = %.4f is off the torso, placed at z = %g (just inside the %s closed section)",
                    e.name.c_str(), p.id.c_str(), z, to, z < 0 ? "lowest" : "highest");
      s.warnings.emplace_back(buf);
      z = to;
    }
    s.clipped.push_back(clamp);
    try {
      s.electrodes.push_back(moves ? placer.place(e.name, z, e.phi + p.dphi) : reference[i]);
    } catch (const AlgorithmError& err) {
      throw AlgorithmError(std::string(err.what()) + " under perturbation " + p.id);
    }
    s.displacement.push_back((s.electrodes.back().xyz - reference[i].xyz).norm());
  }
  return s;
}

} // namespace ecgtwin::coords
