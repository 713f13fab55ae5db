#pragma once
/// The 12-lead ECG of a model from its lead weights and an activation map:
/// V_m(x, t) = AP(t − T(x); APD(x)) on the heart nodes (columns of W), φ(t) = W V_m(t),
/// then the 12 leads (ecg_leads.h). V_m is generated in blocks of 64 nodes at every
/// sample (vectorised over time) and multiplied into φ block by block, so it is never
/// stored as nodes × time and W is read once (not once per sample).
#include "analysis/ecg.h"
#include "forward/ap_template.h"
#include "forward/lead_weights.h"

namespace ecgtwin {

struct EcgOptions {
  double duration_ms = 600; ///< from t = 0
  double dt_ms = 1;         ///< sampling step
};

/// `activation` holds one time (ms) per MODEL node (NaN where none). Throws
/// AlgorithmError naming the first heart node (a column of W) without activation, and
/// UsageError if `activation` does not cover the model's heart nodes.
analysis::Ecg simulate_ecg(const LeadWeights& lw, const Eigen::VectorXd& activation, const ApTemplate& ap,
                           const EcgOptions& options);

/// Activation times per model node from an activation mesh (point data "activation", ms)
/// of the lead weights' model (hash checked) or of a submesh with its index map (.nod).
/// Throws FormatError (no array, map size) or AlgorithmError (hash mismatch, no map).
Eigen::VectorXd read_model_activation(const std::string& activation_path, const std::string& map_path,
                                      const LeadWeights& lw);

} // namespace ecgtwin
