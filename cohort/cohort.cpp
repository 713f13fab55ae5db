#include "cohort/cohort.h"

#include "cohort/sobol.h"
#include "core/errors.h"
#include "core/parse_number.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace ecgtwin::cohort {
namespace {

// The 7 parameters in the order their steps are applied.
struct Param {
  const char* name;
  StepOp op;
  const char* axis;
};
constexpr Param kParams[7] = {{"sca", StepOp::scale, ""},           {"rot-ab", StepOp::rotate, "ab"},
                              {"rot-rl", StepOp::rotate, "rl"},     {"rot-pa", StepOp::rotate, "pa"},
                              {"tra-rl", StepOp::translate, "rl"},  {"tra-pa", StepOp::translate, "pa"},
                              {"tra-si", StepOp::translate, "si"}};

double& bound_of(CohortBounds& b, int k) {
  double* all[7] = {&b.scale, &b.rotate_ab, &b.rotate_rl, &b.rotate_pa,
                    &b.translate_rl, &b.translate_pa, &b.translate_si};
  return *all[k];
}

// A step of parameter k at u ∈ [−1, 1] of its range.
TransformStep step_at(const CohortBounds& bounds, int k, double u) {
  CohortBounds b = bounds;
  const double half = bound_of(b, k);
  TransformStep s;
  s.op = kParams[k].op;
  s.axis = kParams[k].axis;
  s.value = s.op == StepOp::scale ? 1.0 + u * half : u * half;
  return s;
}

std::vector<std::string> sources_of(const std::vector<TransformStep>& steps) {
  for (const auto& s : steps)
    if (s.op == StepOp::scale) return {"activation", "cv"};
  return {"activation"};
}

Variant single(const CohortBounds& bounds, int k, double u) {
  Variant v;
  v.steps = {step_at(bounds, k, u)};
  v.name = short_name(v.steps[0]);
  return v;
}

std::string fmt(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}

nlohmann::ordered_json matrix_json(const Eigen::Matrix4d& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

nlohmann::ordered_json variant_json(const Variant& v) {
  nlohmann::ordered_json j;
  j["name"] = v.name;
  j["steps"] = nlohmann::ordered_json::array();
  for (const auto& s : v.steps) j["steps"].push_back(step_to_json(s));
  j["sources"] = v.sources;
  j["matrix"] = matrix_json(v.matrix);
  if (!v.unit.empty()) j["u"] = v.unit, j["row"] = v.row, j["block"] = v.block;
  if (v.has_clearance) {
    const auto& c = v.clearance;
    j["clearance_mm"] = c.distance;
    j["closest"] = {{"obstacle", c.obstacle},
                    {"heart_point", {c.heart_point.x(), c.heart_point.y(), c.heart_point.z()}},
                    {"obstacle_point", {c.obstacle_point.x(), c.obstacle_point.y(), c.obstacle_point.z()}}};
  }
  return j;
}

// The clearance of v measured; an uncomputed one is an error, never a null in the plan.
void measure_variant(Variant& v, const ClearanceMeasure& measure, const std::string& against) {
  v.clearance = measure(v.matrix);
  if (!std::isfinite(v.clearance.distance) || !v.clearance.heart_point.allFinite() ||
      !v.clearance.obstacle_point.allFinite() || v.clearance.obstacle.empty())
    throw AlgorithmError("variant " + v.name + ": the clearance was not computed (distance " +
                         std::to_string(v.clearance.distance) + " mm against " + against + ")");
  v.has_clearance = true;
}

std::string padded(long i, int width) {
  std::string index = std::to_string(i);
  if (int(index.size()) < width) index.insert(0, size_t(width) - index.size(), '0');
  return index;
}

// The 9 points of one Saltelli row: a, b, then a with coordinate i from b (i = 1..7).
std::vector<Variant> saltelli_row(const CohortBounds& bounds, const CardiacAxes& axes, const double* a,
                                  const double* b, const std::string& prefix, long row) {
  std::vector<Variant> out;
  for (int block = 0; block < 9; ++block) {
    Variant v;
    v.block = block == 0 ? "a" : block == 1 ? "b" : "ab" + std::to_string(block - 1);
    v.name = prefix + "-" + v.block;
    v.row = row;
    for (int k = 0; k < 7; ++k) {
      const double x = block == 1 || block - 2 == k ? b[k] : a[k];
      v.unit.push_back(2.0 * x - 1.0);
      v.steps.push_back(step_at(bounds, k, v.unit.back()));
    }
    v.sources = sources_of(v.steps);
    v.matrix = compose(v.steps, axes).matrix;
    out.push_back(std::move(v));
  }
  return out;
}

} // namespace

PlanKind parse_plan_kind(const std::string& n) {
  if (n == "study") return PlanKind::study;
  if (n == "grid") return PlanKind::grid;
  if (n == "sobol") return PlanKind::sobol;
  if (n == "lhs") return PlanKind::lhs;
  if (n == "saltelli") return PlanKind::saltelli;
  throw UsageError("unknown plan '" + n + "' (use study, grid, sobol, lhs or saltelli)");
}

std::string to_string(PlanKind k) {
  const char* names[] = {"study", "grid", "sobol", "lhs", "saltelli"};
  return names[int(k)];
}

void set_bound(CohortBounds& b, const std::string& text) {
  const auto eq = text.find('=');
  const std::string name = text.substr(0, eq);
  for (int k = 0; k < 7; ++k) {
    if (name != kParams[k].name) continue;
    if (eq == std::string::npos) break;
    const std::optional<double> v = parse_double(text.substr(eq + 1));
    if (!v || !std::isfinite(*v) || *v < 0 || (k == 0 && *v >= 1))
      throw UsageError("bound " + text + ": expected a finite non-negative number" + (k == 0 ? " below 1" : ""));
    bound_of(b, k) = *v;
    return;
  }
  throw UsageError("bound '" + text + "': expected NAME=VALUE with NAME one of sca, rot-ab, rot-rl, "
                   "rot-pa, tra-rl, tra-pa, tra-si");
}

CohortPlan make_plan(const CardiacAxes& axes, const CohortOptions& o) {
  if (o.plan == PlanKind::saltelli) return make_saltelli_plan(axes, o, nullptr, 0, "");
  CohortPlan p;
  p.options = o;
  const CohortBounds& b = o.bounds;
  if (o.plan == PlanKind::study) {
    // The study's order: translations, rotations, scalings.
    for (int k : {4, 6, 5, 1, 2, 3, 0})
      for (double u : {+1.0, -1.0}) p.variants.push_back(single(b, k, u));
  } else if (o.plan == PlanKind::grid) {
    if (o.steps < 2) throw UsageError("a grid needs at least 2 steps per parameter, not " + std::to_string(o.steps));
    for (int k : {4, 6, 5, 1, 2, 3, 0})
      for (int i = 0; i < o.steps; ++i) {
        const double u = -1.0 + 2.0 * i / (o.steps - 1);
        if (std::abs(u) < 1e-12) continue; // the reference itself
        p.variants.push_back(single(b, k, u));
      }
  } else {
    if (o.samples < 1) throw UsageError("a " + to_string(o.plan) + " plan needs at least 1 sample, not " + std::to_string(o.samples));
    const auto pts = o.plan == PlanKind::sobol ? sobol_points(7, o.samples, o.seed)
                                               : latin_hypercube(7, o.samples, o.seed);
    const int width = o.samples > 1000 ? int(std::log10(double(o.samples - 1))) + 1 : 3;
    for (long i = 0; i < o.samples; ++i) {
      Variant v;
      v.name = to_string(o.plan) + "-" + padded(i, width);
      for (int k = 0; k < 7; ++k) v.steps.push_back(step_at(b, k, 2.0 * pts[size_t(i)][size_t(k)] - 1.0));
      p.variants.push_back(v);
    }
  }
  for (Variant& v : p.variants) {
    v.sources = sources_of(v.steps);
    v.matrix = compose(v.steps, axes).matrix;
  }
  return p;
}

CohortPlan make_saltelli_plan(const CardiacAxes& axes, const CohortOptions& o, const ClearanceMeasure* measure,
                              double minimum, const std::string& against) {
  if (o.samples < 2) throw UsageError("a saltelli plan needs at least 2 rows (samples), not " + std::to_string(o.samples));
  CohortPlan p;
  p.options = o;
  if (measure) p.min_clearance = minimum, p.clearance_against = against;
  const int width = o.samples > 10000 ? int(std::log10(double(o.samples - 1))) + 1 : 4;
  const long max_candidates = 10 * o.samples + 100;
  SplitMix64 rng(o.seed);
  std::vector<std::vector<Variant>> rows;
  while (long(rows.size()) < o.samples) {
    if (p.candidate_rows == max_candidates)
      throw AlgorithmError("saltelli plan: only " + std::to_string(rows.size()) + " of " + std::to_string(o.samples) +
                           " rows clear " + fmt(minimum) + " mm against " + against + " after " +
                           std::to_string(max_candidates) + " candidate rows; narrow the bounds");
    double a[7], b[7];
    for (double& x : a) x = rng.uniform();
    for (double& x : b) x = rng.uniform();
    const long candidate = p.candidate_rows++;
    auto row = saltelli_row(o.bounds, axes, a, b, "sal-" + padded(long(rows.size()), width), long(rows.size()));
    bool clear = true;
    for (Variant& v : row) {
      if (!measure) break;
      measure_variant(v, *measure, against);
      if (v.clearance.distance >= minimum) continue;
      clear = false;
      v.name = "sal-x" + padded(candidate, width) + "-" + v.block; // a redrawn candidate row
      v.row = -1;
      p.refused.push_back(v);
    }
    if (clear) rows.push_back(std::move(row));
  }
  for (int block = 0; block < 9; ++block)
    for (const auto& row : rows) p.variants.push_back(row[size_t(block)]);
  return p;
}

void add_clearances(CohortPlan& plan, const std::function<Clearance(const Eigen::Matrix4d&)>& measure,
                    double minimum, const std::string& against, bool drop) {
  plan.min_clearance = minimum;
  plan.clearance_against = against;
  std::vector<Variant> kept;
  for (Variant& v : plan.variants) {
    measure_variant(v, measure, against);
    if (v.clearance.distance >= minimum) {
      kept.push_back(v);
    } else if (drop) {
      plan.refused.push_back(v);
    } else {
      require_clearance(v.clearance, minimum, "variant " + v.name);
    }
  }
  plan.variants = kept;
}

std::string plan_json(const CohortPlan& p, const std::string& axes_path) {
  nlohmann::ordered_json j;
  j["units"] = {{"length", "mm"}, {"angle", "deg"}, {"scale", "factor"}, {"clearance", "mm"}};
  j["plan"] = to_string(p.options.plan);
  j["axes"] = axes_path;
  if (p.options.plan == PlanKind::grid) j["steps"] = p.options.steps;
  if (p.options.plan == PlanKind::sobol || p.options.plan == PlanKind::lhs || p.options.plan == PlanKind::saltelli) {
    j["samples"] = p.options.samples;
    j["seed"] = p.options.seed;
    j["sampler"] = p.options.plan == PlanKind::sobol
                       ? "Sobol, Joe-Kuo new-joe-kuo-6.21201 direction numbers, Gray-code order, "
                         "digital shift from SplitMix64(seed) (none if seed = 0)"
                   : p.options.plan == PlanKind::lhs
                       ? "Latin hypercube, SplitMix64(seed), Fisher-Yates"
                       : "Saltelli: per row a then b, 7 uniforms each from SplitMix64(seed) (Monte Carlo); "
                         "blocks a, b, ab1..ab7 (ab_i = a with coordinate i from b), variants in block order";
  }
  if (p.options.plan == PlanKind::saltelli) {
    for (const auto& param : kParams) j["parameters"].push_back(param.name);
    j["candidate_rows"] = p.candidate_rows;
    j["redrawn_rows"] = p.candidate_rows - p.options.samples;
  }
  CohortBounds b = p.options.bounds;
  nlohmann::ordered_json bounds;
  for (int k = 0; k < 7; ++k) bounds[kParams[k].name] = bound_of(b, k);
  j["bounds"] = bounds;
  j["step_order"] = {"scale", "rotate ab", "rotate rl", "rotate pa", "translate rl", "translate pa",
                     "translate si"};
  j["sources"] = {{"activation", "reference activation reused node for node"},
                  {"cv", "activation recomputed with the prescribed conduction velocities"}};
  if (!p.clearance_against.empty()) {
    j["clearance_against"] = p.clearance_against;
    j["min_clearance_mm"] = p.min_clearance;
  }
  j["variants"] = nlohmann::ordered_json::array();
  for (const auto& v : p.variants) j["variants"].push_back(variant_json(v));
  if (!p.refused.empty()) {
    j["refused"] = nlohmann::ordered_json::array();
    for (const auto& v : p.refused) j["refused"].push_back(variant_json(v));
  }
  return j.dump(2) + '\n';
}

} // namespace ecgtwin::cohort
