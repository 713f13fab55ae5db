#pragma once
/// The action-potential template of the transmembrane sources (ap.json) and the APD rule
/// (docs/source_model.md gives the physiology, sources and units of every parameter).
///
///   V(τ) = rest                                                          τ < 0
///   V(τ) = rest + max(0, A − s·τ) · (1 − e^(−τ/τ_up)) · 1/(1 + e^((τ − APD)/τ_rep))   τ ≥ 0
///
/// with A = peak − rest, τ = t − T(x) the time since activation: a fast upstroke (τ_up), a
/// plateau that declines by s = plateau_slope mV/ms (phase 2), and phase-3 repolarisation
/// (logistic, τ_rep) centred on the APD (the time from activation to the logistic's half).
/// The APD of a node (Gillette et al. 2022: linear in activation time, plus gradients):
///
///   APD(x) = APD₀ − k·(T(x) − T_min) − ΔAPD_tm·e(x) − ΔAPD_ab·(1 − z(x)) − ΔAPD_lr·v(x)
///
/// e ∈ [0, 1] the transmural coordinate (0 endocardium, 1 epicardium: point data
/// `transmural` of `ecgtwin anatomy`), z ∈ [0, 1] the apico-basal coordinate (0 apex,
/// 1 base; apicobasal_coordinate()), v ∈ [0, 1] the LV–RV coordinate (0 LV, 1 RV;
/// ventricle_coordinate()). APD₀ is the APD of the earliest-activated endocardial basal
/// LV tissue; ΔAPD_tm > 0 shortens the epicardium, ΔAPD_ab > 0 the apex, ΔAPD_lr > 0 the RV.
/// ap.json: {"units": {"rest": "mV", "peak": "mV", "tau_up": "ms", "plateau_slope": "mV/ms",
///   "tau_rep": "ms", "apd0": "ms", "k": "1", "transmural_ms": "ms", "apicobasal_ms": "ms",
///   "lvrv_ms": "ms"},
///   "rest": -85, "peak": 25, ...}; every key optional (its default stays), no other key.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace ecgtwin::forward {

/// Ventricular coordinates per MODEL node that the APD gradients act on (NaN: none).
struct ApdCoordinates {
  Eigen::VectorXd transmural; ///< 0 endocardium .. 1 epicardium; empty = not known
  Eigen::VectorXd apicobasal; ///< 0 apex .. 1 base; empty = not known
  Eigen::VectorXd ventricle;  ///< 0 LV .. 1 RV; empty = not known
};

struct ApTemplate {
  double rest = -85;           ///< resting potential, mV
  double peak = 25;            ///< potential at the start of the plateau, mV (> rest)
  double tau_up = 0.5;         ///< upstroke time constant, ms (> 0)
  double plateau_slope = 0.09; ///< phase-2 decline, mV/ms (≥ 0)
  double tau_rep = 24;         ///< phase-3 logistic time constant, ms (> 0)
  double apd0 = 320;           ///< APD at the earliest-activated endocardial base, ms (> 0)
  double k = 0.6;              ///< APD shortening per ms of activation delay (1, ≥ 0)
  double transmural_ms = 30;   ///< APD endocardium − epicardium, ms
  double apicobasal_ms = 30;   ///< APD base − apex, ms
  double lvrv_ms = 0;          ///< APD LV − RV, ms (> 0: the RV's shorter)

  /// APD (ms) of a node activated at `t_act` (earliest activation `t_min`) at transmural
  /// coordinate `e`, apico-basal coordinate `z` and LV–RV coordinate `v` (each clamped to
  /// [0, 1]).
  double apd(double t_act, double t_min, double e = 0, double z = 1, double v = 0) const;
  /// V_m (mV) `tau` ms after activation, for the given APD.
  double value(double tau, double apd_ms) const;
  /// The steepest phase-3 slope (mV/ms, negative) at this APD, for the docs and checks.
  double max_repolarisation_rate(double apd_ms) const;
};

/// APD (ms) of every entry of `node_activation` (node ids `nodes` into `coords`; nodes
/// empty = identity). Throws AlgorithmError naming the node if an APD comes out ≤ 0 and
/// AlgorithmError if a gradient is non-zero but its coordinate is not known for a node
/// ("give the activation as a mesh with point data 'transmural'", or set the gradient 0).
Eigen::VectorXd node_apds(const ApTemplate& ap, const Eigen::VectorXd& node_activation,
                          const ApdCoordinates& coords, const std::vector<int>& nodes = {});

/// Reads ap.json; throws FormatError naming the file and key on an unknown key, a wrong
/// type or unit, a non-positive time constant or APD₀, peak ≤ rest, a negative k or
/// plateau slope, or malformed JSON.
ApTemplate read_ap_template(const std::string& path);
void write_ap_template(const std::string& path, const ApTemplate& ap);

} // namespace ecgtwin::forward
