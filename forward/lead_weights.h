#pragma once
/// Lead weights of a model: W (#electrodes by #heart nodes) with φ = W V_m (mV), built
/// from one solver set-up shared by every electrode (linear_solver.h), and their
/// files: `lf.json` (metadata: model hash, electrodes, heart node ids, conductivities,
/// reference, solver) beside `lf.npy` (W, float64, C order; np.load reads it).
#include "forward/conductivity.h"
#include "forward/linear_solver.h"
#include "io/npy.h"

#include <string>
#include <vector>

namespace ecgtwin::forward {

/// One electrode site as electrodes.json gives it (coords/electrode_sets.h writes it):
/// {"electrodes": [{"name": "V1", "xyz": [x, y, z], "node": model_node_id, ...}]}.
struct ElectrodeSite {
  std::string name;
  Eigen::Vector3d xyz{0, 0, 0}; ///< mm
  long node = -1;               ///< model node id as written (the nearest node to xyz is used)
};

/// Reads electrodes.json; throws FormatError naming the file and the electrode.
std::vector<ElectrodeSite> read_electrode_sites(const std::string& path);

struct LeadFieldOptions {
  std::string reference;     ///< electrode name whose node is grounded; "" = the first
  double max_offset_mm = 5;  ///< off the model: farther than this and than one local edge from every node
  SolverOptions solver;      ///< CHOLMOD or AMG-CG (automatic: by model size, linear_solver.h)
};

struct LeadWeights {
  std::vector<std::string> electrodes; ///< names, one per row of W
  std::vector<long> electrode_nodes;   ///< model node per electrode
  std::vector<int> heart_nodes;        ///< model node per column of W (nodes of heart-muscle tets)
  RowMatrix W;                         ///< mV of electrode potential per mV of V_m
  std::string mesh_hash;               ///< geometry/mesh_hash.h of the model
  std::string reference;               ///< grounded electrode (its row is 0)
  Conductivities conductivities;
  std::string solver;                  ///< "cholmod" or "amg" (the one used; metadata only)
};

/// The model node of each electrode, as compute_lead_weights places them: the node of the
/// model's outer boundary nearest to its position (the lowest id among equally near
/// ones). Throws AlgorithmError naming an electrode farther than max_offset_mm and than
/// the longest edge around that node.
std::vector<long> place_electrode_nodes(const TetMesh& model, const std::vector<ElectrodeSite>& sites,
                                        const LeadFieldOptions& options);

/// The nodes of the heart-muscle tets (myocardium, endocardium) of `model`, sorted: the
/// nodes whose transmembrane sources W maps. Throws AlgorithmError when there are none.
std::vector<int> heart_nodes_of(const TetMesh& model, const TagTable& tags);

/// Assembles the bulk (σ_i + σ_e in the heart) and intracellular stiffness of `model`,
/// factorises (or sets up AMG) once, solves one lead field per electrode and forms W. Throws
/// AlgorithmError naming an electrode that is off the model or a tissue without a
/// conductivity; UsageError for an unknown reference name.
LeadWeights compute_lead_weights(const TetMesh& model, const TagTable& tags, const Conductivities& c,
                                 const std::vector<ElectrodeSite>& sites, const LeadFieldOptions& options);

/// The lead weights of several electrode sets of one model and conductivity field, one
/// per set in order, from one assembly and one solver set-up: the system is grounded at
/// the first set's reference node. CHOLMOD solves each set's electrode nodes as one batch
/// (the solves of its own call); AMG solves every distinct node once. A set whose
/// reference node is the first set's has W byte-identical to its own call (either
/// solver). A set with another reference r gets W_e = W_e^g - W_r^g (potentials are
/// differences: the ground only shifts Z by a constant, which K_i maps to 0), equal to
/// its own call up to rounding (CHOLMOD) or the solver tolerance (AMG). Throws as
/// compute_lead_weights, naming the set (0-based) for a reference that is not in it.
std::vector<LeadWeights> compute_lead_weight_sets(const TetMesh& model, const TagTable& tags,
                                                  const Conductivities& c,
                                                  const std::vector<std::vector<ElectrodeSite>>& sets,
                                                  const LeadFieldOptions& options);

/// Writes `json_path` and its `.npy` sibling (same stem) atomically, the JSON last.
void write_lead_weights(const std::string& json_path, const LeadWeights& lw);
/// Reads them back; throws FormatError naming the file on any inconsistency.
LeadWeights read_lead_weights(const std::string& json_path);

} // namespace ecgtwin::forward
