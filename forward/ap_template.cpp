#include "forward/ap_template.h"

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/json_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ecgtwin::forward {
namespace {

struct Field {
  const char* key;
  double ApTemplate::*v;
  const char* unit;
};
constexpr Field kFields[] = {
    {"rest", &ApTemplate::rest, "mV"},       {"peak", &ApTemplate::peak, "mV"},
    {"tau_up", &ApTemplate::tau_up, "ms"},   {"plateau_slope", &ApTemplate::plateau_slope, "mV/ms"},
    {"tau_rep", &ApTemplate::tau_rep, "ms"}, {"apd0", &ApTemplate::apd0, "ms"},
    {"k", &ApTemplate::k, "1"},              {"transmural_ms", &ApTemplate::transmural_ms, "ms"},
    {"apicobasal_ms", &ApTemplate::apicobasal_ms, "ms"}, {"lvrv_ms", &ApTemplate::lvrv_ms, "ms"}};

const Field* field(const std::string& key) {
  for (const auto& f : kFields)
    if (key == f.key) return &f;
  return nullptr;
}

double clamp01(double x) { return std::min(1.0, std::max(0.0, x)); }

} // namespace

double ApTemplate::apd(double t_act, double t_min, double e, double z, double v) const {
  return apd0 - k * (t_act - t_min) - transmural_ms * clamp01(e) - apicobasal_ms * (1 - clamp01(z)) -
         lvrv_ms * clamp01(v);
}

double ApTemplate::value(double tau, double apd_ms) const {
  if (!(tau >= 0)) return rest;
  const double up = 1 - std::exp(-tau / tau_up);
  const double plateau = std::max(0.0, peak - rest - plateau_slope * tau);
  const double down = 1 / (1 + std::exp(std::min(700.0, (tau - apd_ms) / tau_rep)));
  return rest + plateau * up * down;
}

double ApTemplate::max_repolarisation_rate(double apd_ms) const {
  double best = 0;
  for (double tau = apd_ms - 6 * tau_rep; tau <= apd_ms + 6 * tau_rep; tau += 0.05)
    best = std::min(best, (value(tau + 0.025, apd_ms) - value(tau - 0.025, apd_ms)) / 0.05);
  return best;
}

Eigen::VectorXd node_apds(const ApTemplate& ap, const Eigen::VectorXd& T, const ApdCoordinates& c,
                          const std::vector<int>& nodes) {
  const Eigen::Index n = T.size();
  const double tmin = n ? T.minCoeff() : 0;
  Eigen::VectorXd apd(n);
  for (Eigen::Index h = 0; h < n; ++h) {
    const long node = nodes.empty() ? long(h) : nodes[size_t(h)];
    auto coordinate = [&](const Eigen::VectorXd& v, double gradient, const char* name, double neutral) {
      if (gradient == 0) return neutral;
      if (node >= v.size() || !std::isfinite(v[node]))
        throw AlgorithmError("sources: node " + std::to_string(node) + " has no " + name +
                             " coordinate but ap.json sets a " + name + " APD gradient (give the activation as a "
                             "mesh with point data 'transmural' and the tissue tags of `ecgtwin anatomy`, or set "
                             "the gradient to 0)");
      return v[node];
    };
    const double e = coordinate(c.transmural, ap.transmural_ms, "transmural", 0);
    const double z = coordinate(c.apicobasal, ap.apicobasal_ms, "apicobasal", 1);
    const double v = coordinate(c.ventricle, ap.lvrv_ms, "LV-RV", 0);
    apd[h] = ap.apd(T[h], tmin, e, z, v);
    if (!(apd[h] > 0)) {
      std::ostringstream m;
      m << "sources: node " << node << " (activated at " << T[h] << " ms) gets APD " << apd[h]
        << " ms <= 0; raise apd0 or lower k or the gradients in ap.json";
      throw AlgorithmError(m.str());
    }
  }
  return apd;
}

ApTemplate read_ap_template(const std::string& path) {
  const nlohmann::json j = read_json(path);
  if (!j.is_object()) throw FormatError(path, "expected a JSON object");
  ApTemplate ap;
  for (const auto& [key, value] : j.items()) {
    if (key == "units") {
      if (!value.is_object()) throw FormatError(path, "units: expected an object");
      for (const auto& [ukey, unit] : value.items()) {
        const Field* f = field(ukey);
        if (!f) throw FormatError(path, "units." + ukey + ": unknown key");
        if (unit != f->unit) throw FormatError(path, "units." + ukey + ": expected \"" + f->unit + "\"");
      }
      continue;
    }
    const Field* f = field(key);
    if (!f) throw FormatError(path, key + ": unknown key");
    if (!value.is_number() || !std::isfinite(value.get<double>()))
      throw FormatError(path, key + ": expected a finite number");
    ap.*(f->v) = value.get<double>();
  }
  for (const char* key : {"tau_up", "tau_rep", "apd0"})
    if (!(ap.*(field(key)->v) > 0)) throw FormatError(path, std::string(key) + ": must be positive");
  if (ap.k < 0) throw FormatError(path, "k: must not be negative");
  if (ap.plateau_slope < 0) throw FormatError(path, "plateau_slope: must not be negative");
  if (!(ap.peak > ap.rest)) throw FormatError(path, "peak: must be above rest");
  return ap;
}

void write_ap_template(const std::string& path, const ApTemplate& ap) {
  nlohmann::ordered_json j, units;
  for (const auto& f : kFields) units[f.key] = f.unit;
  j["units"] = units;
  for (const auto& f : kFields) j[f.key] = ap.*(f.v);
  write_atomically(path, [&](std::ostream& os) { os << j.dump(1) << '\n'; });
}

} // namespace ecgtwin::forward
