#pragma once
/// R-peak detection: a modified Pan-Tompkins detector fused across leads. Per usable lead:
/// zero-phase Butterworth band-pass (5-15 Hz), five-point derivative, squaring, centred
/// moving-window integration (150 ms); each lead's integrated signal is divided by its 98th
/// percentile and the leads are averaged. On the fused signal: peaks at least a refractory
/// period apart, Pan-Tompkins adaptive signal/noise levels (threshold NPK + 0.25 (SPK - NPK),
/// learnt over the first 2 s), T-wave rejection within 360 ms by slope, search-back at half
/// the threshold after 1.66 mean RR. Every beat is then placed on each lead, on the
/// (filtered) lead within its QRS extent near the fused peak (+-qrs_half_window_ms), by the
/// fiducial rule below; since all filters are zero-phase the positions carry no filter delay.
///
/// Fiducial of each lead's QRS (RFiducial): `r_wave` (default) is the apex of the R wave,
/// the positive deflection, also when it is small (the r of rS, the r before a QS): how the
/// LUDB cardiologists mark the QRS peak (on the shared record, 17 of the 18 complexes whose
/// dominant deflection is negative, in III, aVR and V1, are marked on their r). `dominant` is
/// the sample of largest |deflection| from the lead's pre-QRS level (mean of the flattest
/// 20 ms in the 100 ms before the QRS extent), of either sign: the S nadir of an rS complex.
/// docs/analysis.md compares both against the annotations.
#include "analysis/ecg.h"

#include <Eigen/Core>
#include <vector>

namespace ecgtwin::analysis {

enum class RFiducial {
  r_wave,   ///< apex of the positive R (r) wave; for a predominantly negative complex the r before the deepest point
  dominant  ///< largest |x - pre-QRS level| in the QRS extent, either sign
};

struct RPeakOptions {
  double band_low_hz = 5.0, band_high_hz = 15.0; ///< Pan-Tompkins band
  int band_order = 2;                 ///< band-pass prototype order
  double integration_ms = 150.0;      ///< moving-window integration width
  double refractory_ms = 200.0;       ///< no two beats closer than this
  double t_wave_ms = 360.0;           ///< a peak this soon after a beat must have half its slope
  double searchback_rr = 1.66;        ///< search back after this many mean RR intervals
  double learning_s = 2.0;            ///< initial threshold learning period
  double qrs_half_window_ms = 60.0;   ///< refinement window around the fused peak
  int reference_lead = -1;            ///< lead whose R times the beats; -1: the most prominent R
  double min_strength = 4.0;          ///< a beat's fused energy must reach this x its median over the record
  RFiducial fiducial = RFiducial::r_wave; ///< which point of each lead's QRS is its R (see above)
};

struct RPeaks {
  std::vector<long> beats;    ///< sample of each beat: the R of the reference lead (ascending)
  int reference_lead = -1;    ///< column of the reference lead
  Eigen::MatrixXi lead_r;     ///< #beats by #leads: sample of each lead's R, i.e. its fiducial (-1: lead not usable)
  std::vector<long> fused;    ///< sample of each beat's fused energy peak
  std::vector<double> strength; ///< each beat's fused energy / its median over the record
  RFiducial fiducial = RFiducial::r_wave; ///< the rule lead_r was placed with
};

/// Candidates weaker than min_strength are never beats (white noise has no beat).
/// Detects the beats of `ecg` (already filtered) using the columns with usable[j] true.
/// Returns no beats (rather than throwing) when none is found. Throws UsageError if
/// `usable` has the wrong size or the record is shorter than the filter padding.
RPeaks detect_r_peaks(const Ecg& ecg, const std::vector<bool>& usable, const RPeakOptions& opt = {});

} // namespace ecgtwin::analysis
