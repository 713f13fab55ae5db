#pragma once
/// The 12-lead ECG of a model from its lead weights and an activation map:
/// V_m(x, t) = AP(t − T(x); APD(x)) on the heart nodes (columns of W), φ(t) = W V_m(t),
/// then the 12 leads (ecg_leads.h). V_m is generated in blocks of 64 nodes at every
/// sample (vectorised over time) and multiplied into φ block by block, so it is never
/// stored as nodes × time and W is read once (not once per sample).
#include "signal/ecg.h"
#include "forward/ap_template.h"
#include "forward/lead_weights.h"
#include "core/mesh.h"

namespace ecgtwin::forward {

struct EcgOptions {
  double duration_ms = 600; ///< from t = 0
  double dt_ms = 1;         ///< sampling step
};

/// `activation` holds one time (ms) per MODEL node (NaN where none). Throws
/// AlgorithmError naming the first heart node (a column of W) without activation, and
/// UsageError if `activation` does not cover the model's heart nodes.
/// `coords` (per model node) feed the APD gradients (node_apds; empty: the gradients of
/// `ap` must be 0).
Ecg simulate_ecg(const LeadWeights& lw, const Eigen::VectorXd& activation, const ApTemplate& ap,
                           const EcgOptions& options, const ApdCoordinates& coords = {});

/// Apico-basal coordinate per node (0 apex .. 1 base; NaN where `activation` is NaN): the
/// projection of the activated nodes on their principal (long) axis, scaled to [0, 1],
/// oriented so that the base is the end with more tissue in its 15 % slab (the open,
/// wide end; the apex is a cap).
Eigen::VectorXd apicobasal_coordinate(const Points& V, const Eigen::VectorXd& activation);

/// The APD coordinates of a mesh: point data `transmural` (−1, off the wall, becomes NaN;
/// empty when the mesh has none), apicobasal_coordinate() and ventricle_coordinate() of
/// its tags in the default numbering (empty without both ventricular blood pools).
ApdCoordinates apd_coordinates(const TetMesh& mesh, const Eigen::VectorXd& activation);

/// Activation times per model node from an activation mesh (point data "activation", ms)
/// of the lead weights' model (hash checked) or of a submesh with its index map (.nod).
/// Throws FormatError (no array, map size) or AlgorithmError (hash mismatch, no map).
/// With `coords`, also the APD coordinates (apd_coordinates) of the activation mesh, per
/// model node.
Eigen::VectorXd read_model_activation(const std::string& activation_path, const std::string& map_path,
                                      const LeadWeights& lw, ApdCoordinates* coords = nullptr);

} // namespace ecgtwin::forward
