#pragma once
/// The exact solution used to verify the Eikonal solver: a point source in a homogeneous
/// anisotropic medium, T(x) = sqrt((x−x₀)ᵀ D⁻¹ (x−x₀)), and its error statistics by
/// distance band. Shared by tests/eikonal and bench/eikonal so both score the same way.
#include "forward/eikonal_activation.h"
#include "forward/eikonal.h"

#include <vector>

namespace ecgtwin::forward {

struct PointSource {
  Eigen::Vector3d x0{0, 0, 0};    ///< source, mm
  Eigen::Vector3d fibre{1, 0, 0}; ///< fibre direction (normalised inside)
  Eigen::Vector3d sheet{0, 1, 0}; ///< sheet direction (orthonormalised against fibre)
  double vf = 0.6, vs = 0.4, vn = 0.2; ///< velocities, mm/ms (= m/s)
  double t0 = 0;                  ///< time at x0, ms
};

/// #V exact times (ms).
Eigen::VectorXd exact_point_source(const Points& V, const PointSource& p);
/// The metric of the medium, the same for every one of `tets` tets.
TetMetrics uniform_metrics(long tets, const PointSource& p);
/// #V initial times: exact within Euclidean distance `ball` (mm) of x0, +inf elsewhere.
/// The nearest node always gets its exact time, so the ball is never empty.
Eigen::VectorXd point_source_initial(const Points& V, const PointSource& p, double ball);

/// Solver options for the factored scheme on this problem: one factor source at x0 (time
/// t0, the medium's metric), the source of every node with a finite `initial` time.
EikonalOptions point_source_factored(const PointSource& p, const Eigen::VectorXd& initial);

/// Error statistics of one band of Euclidean distance from the source [lo, hi) in edge
/// lengths h. Relative error = (T − T_exact) / T_exact; `max_rel` is the largest |·|.
struct BandError {
  double lo = 0, hi = 0; ///< in edge lengths
  long count = 0;        ///< nodes in the band
  double max_rel = 0, mean_rel = 0; ///< of |relative error|
  double max_abs = 0;    ///< ms
  double min_signed_rel = 0, max_signed_rel = 0; ///< (over- or underestimate)
};

/// Errors by the bands of the issue (3–6, 6–12, 12–24, >24 edge lengths, the last with
/// hi = +inf) and one band over every node beyond `skip` edge lengths (hi = -1 marks it).
/// Nodes with non-finite computed times count as infinitely wrong.
std::vector<BandError> band_errors(const Points& V, const Eigen::VectorXd& computed,
                                   const Eigen::VectorXd& exact, const Eigen::Vector3d& x0,
                                   double h, double skip = 3.0);

} // namespace ecgtwin::forward

#include "core/mesh.h"
#include <cstdint>

namespace ecgtwin::forward {

/// A generated multi-stimulus problem with an exact solution: a homogeneous anisotropic
/// Kuhn-tet block, one random fibre/sheet frame, fibre/normal speed ratio in
/// [1, max_ratio], point stimuli at random nodes with random onsets;
/// T(x) = min_i t0_i + sqrt((x − x0_i)ᵀ D⁻¹ (x − x0_i)).
struct FrontsCase {
  TetMesh mesh;
  double h = 1;                   ///< edge length of the cubes, mm
  Eigen::Vector3d fibre, sheet;   ///< unit, orthonormal
  double vf = 0.6, vs = 0.4, vn = 0.2; ///< mm/ms
  std::vector<long> nodes;        ///< stimulated node ids
  std::vector<double> onsets;     ///< ms
};

/// The case of `seed`: block `size` (mm) with cubes of edge h, `stimuli` stimuli, onsets
/// uniform in [0, max_onset] ms, vn = 0.2 mm/ms, vf = ratio·vn, vs between them.
/// The same seed gives the same case on every platform (own generator, no std::
/// distributions) at any h: stimulus positions are drawn in mm and snapped to nodes.
FrontsCase fronts_case(std::uint64_t seed, const Eigen::Vector3d& size, double h, int stimuli,
                       double max_ratio, double max_onset = 40);

/// The exact solution of a case and, per node, the stimulus that activates it.
struct FrontsExact {
  Eigen::VectorXd time;   ///< #V ms
  std::vector<int> first; ///< #V index of the activating stimulus
};
FrontsExact fronts_exact(const FrontsCase& c);
/// The same for stimulus k alone.
Eigen::VectorXd fronts_exact_single(const FrontsCase& c, int k);

/// Scores of a computed solution: early nodes ((T − E)/τ < −1e-6 with τ = E − t0 the
/// travel time from the activating stimulus, or T < E − 1e-9 ms at a stimulus), and
/// |T − E|/τ by bands of Euclidean distance from the activating stimulus (3–6, 6–12,
/// 12–24, >24 edge lengths, then everything beyond 3 with hi = −1).
struct FrontsScore {
  long nodes = 0, early = 0;
  double worst_early_rel = 0, worst_early_ms = 0; ///< most negative (T − E)/τ and T − E
  double max_abs = 0;                              ///< max |T − E| beyond 3 edge lengths, ms
  std::vector<BandError> bands;
};
FrontsScore fronts_score(const FrontsCase& c, const FrontsExact& e, const Eigen::VectorXd& computed);

/// The solver's activation of a case from the stimuli `which` (indices into c.nodes), each
/// a node site of its own onset; `factored` picks the scheme.
Activation activate_fronts_case(const FrontsCase& c, const std::vector<int>& which, bool factored);

} // namespace ecgtwin::forward

namespace ecgtwin::forward {

/// A heterogeneous problem with an exact solution from Fermat's principle: the box
/// [0, size] of Kuhn tets (cubes of edge h), an isotropic fast layer z < depth (speed
/// v_fast, mm/ms) under isotropic slow tissue z > depth (v_slow), one point stimulus at
/// t = 0 at the node x0 inside the fast layer. depth and x0 lie on the grid.
struct LayeredCase {
  TetMesh mesh;
  TetMetrics metrics;
  double h = 1, depth = 2, v_fast = 2, v_slow = 0.6;
  Eigen::Vector3d x0{0, 0, 0};
  long source = -1; ///< the node at x0
};
/// Throws UsageError when depth or x0 is not on the grid or x0 is not in the fast layer.
LayeredCase layered_case(const Eigen::Vector3d& size, double h, double depth, double v_fast, double v_slow,
                         const Eigen::Vector3d& x0);

/// The exact first arrival at x. In the fast layer the straight path (the layer is convex
/// and homogeneous): |x − x0| / v_fast. In the slow tissue a path through the interface
/// point p: min_p |p − x0| / v_fast + |x − p| / v_slow (refraction; p lies in the vertical
/// plane through x0 and x, between their projections), a convex function of one variable
/// minimised by bisection on its derivative to rounding. Computed without the solver.
double layered_exact_time(const LayeredCase& c, const Eigen::Vector3d& x);
Eigen::VectorXd layered_exact(const LayeredCase& c);

/// The solver's times on the case: the stimulus node at 0; factored: one factor source at
/// x0 with the fast layer's metric (so the correction acts in the fast layer only).
Eigen::VectorXd solve_layered_case(const LayeredCase& c, bool factored, EikonalStats* stats = nullptr);

/// Max |T − exact| (ms) and max |T − exact| / exact over the nodes at least `skip` mm
/// from x0, and the same over the slow tissue's nodes only.
struct LayeredError {
  long nodes = 0, slow_nodes = 0;
  double max_abs = 0, max_rel = 0, slow_max_abs = 0, slow_max_rel = 0, min_signed = 0;
};
LayeredError layered_error(const LayeredCase& c, const Eigen::VectorXd& computed, const Eigen::VectorXd& exact,
                           double skip = 1.0);

} // namespace ecgtwin::forward
