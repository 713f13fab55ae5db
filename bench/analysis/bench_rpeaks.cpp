// bench_rpeaks RECORD [--repeat N] [--lead NAME] [--fiducial r|dominant]: runs the study filter and the fused R
// detector of ecgtwin::analysis on a record, N times, and prints JSON: the per-lead R
// samples and the mean wall time per call of filtering and of detection (ms), also per lead.
// With --lead only that lead is read, filtered and used for detection (a single-lead run:
// its times are those of one lead alone, not a 12-lead run divided by 12).
#include "analysis/beats.h"
#include "analysis/ecg_filter.h"
#include "analysis/r_peaks.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstring>
#include <ctime>
#include <iostream>

using namespace ecgtwin::analysis;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: bench_rpeaks RECORD [--repeat N] [--lead NAME] [--fiducial r|dominant]\n";
    return 2;
  }
  int repeat = 20;
  std::string lead;
  RPeakOptions popt;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--repeat")) repeat = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--lead")) lead = argv[i + 1];
    else if (!std::strcmp(argv[i], "--fiducial")) popt.fiducial = std::strcmp(argv[i + 1], "dominant") ? RFiducial::r_wave : RFiducial::dominant;
  }
  try {
    Ecg raw = standard_12_leads(read_ecg(argv[1]));
    std::vector<std::string> notes;
    const Sos sos = design_study_filter(raw.fs_hz, {}, notes);
    if (!lead.empty()) {
      const int k = raw.lead_index(lead);
      if (k < 0) throw std::runtime_error("no lead " + lead);
      raw.mv = Eigen::MatrixXd(raw.mv.col(k));
      raw.leads = {raw.leads[k]};
    }
    const long nl = raw.mv.cols();
    std::vector<bool> usable(static_cast<size_t>(nl), true);
    using clock = std::chrono::steady_clock;
    auto cpu = [] {
      timespec t;
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
      return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
    };
    Ecg f;
    RPeaks r;
    const auto t0 = clock::now();
    const double c0 = cpu();
    for (int k = 0; k < repeat; ++k) f = filter_ecg(raw, sos);
    const auto t1 = clock::now();
    const double c1 = cpu();
    for (int k = 0; k < repeat; ++k) r = detect_r_peaks(f, usable, popt);
    const auto t2 = clock::now();
    const double c2 = cpu();
    const double filt = std::chrono::duration<double, std::milli>(t1 - t0).count() / repeat;
    const double det = std::chrono::duration<double, std::milli>(t2 - t1).count() / repeat;
    const long nused = nl;
    nlohmann::json j;
    j["units"] = {{"time", "ms"}, {"r", "samples"}};
    j["record"] = argv[1];
    j["fs_hz"] = raw.fs_hz;
    j["samples"] = raw.samples();
    j["leads_used"] = nused;
    j["filter_cpu_ms"] = (c1 - c0) / repeat;
    j["detect_cpu_ms"] = (c2 - c1) / repeat;
    j["filter_ms"] = filt;
    j["detect_ms"] = det;
    j["filter_ms_per_lead"] = filt / nl;
    j["filter_cpu_ms_per_lead"] = (c1 - c0) / repeat / nl;
    j["detect_cpu_ms_per_lead"] = (c2 - c1) / repeat / nl;
    j["detect_ms_per_lead"] = det / nused;
    j["beats"] = r.beats;
    j["strength"] = r.strength;
    j["fiducial"] = popt.fiducial == RFiducial::dominant ? "dominant" : "r_wave";
    j["reference_lead"] = r.reference_lead >= 0 ? raw.leads[r.reference_lead] : "";
    for (long l = 0; l < nl; ++l) {
      std::vector<int> v;
      for (long b = 0; b < r.lead_r.rows(); ++b) v.push_back(r.lead_r(b, l));
      j["lead_r"][raw.leads[l]] = v;
    }
    std::cout << j.dump() << '\n';
  } catch (const std::exception& e) {
    std::cerr << "bench_rpeaks: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
