// ecgtwin compare: a reference ECG against variants (ECG CSV or WFDB): R/S/T peak
// variation, relative rmse, correlation, normalised L2 difference, per lead and averaged.
// See docs/analysis.md.
#include "analysis/compare.h"
#include "common.h"
#include "core/atomic_file.h"
#include "core/errors.h"

#include <iostream>
#include <sstream>

namespace ecgtwin::cli {

void verb_compare(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto ref = std::make_shared<std::string>();
  auto variants = std::make_shared<std::vector<std::string>>();
  auto opt = std::make_shared<analysis::CompareOptions>();
  auto qrs = std::make_shared<std::vector<double>>(std::vector<double>{opt->qrs_from_ms, opt->qrs_to_ms});
  auto tw = std::make_shared<std::vector<double>>(std::vector<double>{opt->t_from_ms, opt->t_to_ms});
  auto* sub = app.add_subcommand("compare", "Compare a reference ECG with variants: peaks, rmse, CC, L2 (CSV)");
  add_input(sub, *ref, "REFERENCE", "Reference ECG (CSV or WFDB .hea)");
  sub->add_option("VARIANTS", *variants, "Variant ECGs on the reference's time grid")
      ->required()->check(CLI::ExistingFile);
  add_output(sub, *c, "Metrics CSV (stdout if absent)", false);
  add_quiet(sub, *c);
  sub->add_option("--qrs-window", *qrs, "QRS window FROM,TO in ms (R and S peaks)")->expected(2)->delimiter(',')
      ->capture_default_str();
  sub->add_option("--t-window", *tw, "T window FROM,TO in ms (T peak); default from 150 ms to the end of the beat")
      ->expected(2)->delimiter(',');
  sub->callback([c, ref, variants, opt, qrs, tw] {
    analysis::CompareOptions o = *opt;
    o.qrs_from_ms = (*qrs)[0];
    o.qrs_to_ms = (*qrs)[1];
    o.t_from_ms = (*tw)[0];
    o.t_to_ms = (*tw)[1];
    if (!(o.qrs_from_ms < o.qrs_to_ms) || !(o.t_from_ms < o.t_to_ms))
      throw UsageError("compare: a window needs FROM < TO");
    const analysis::Ecg r = analysis::read_ecg(*ref);
    std::vector<analysis::Ecg> vs;
    for (const auto& v : *variants) vs.push_back(analysis::read_ecg(v));
    const analysis::Comparison cmp = analysis::compare_ecgs(r, vs, o);
    if (c->output.empty()) {
      analysis::write_comparison_csv(std::cout, cmp);
      return;
    }
    write_atomically(c->output, [&](std::ostream& out) { analysis::write_comparison_csv(out, cmp); });
    log(*c, "compare", "wrote " + c->output + " (" + std::to_string(vs.size()) + " variants)");
  });
}

} // namespace ecgtwin::cli
