#pragma once
/// Electrode perturbations of the study: every electrode moved by up to ±20% of the torso
/// height along SI (dz = ±0.20) and by up to ±10% circumferentially (dphi = ±0.10), each
/// in `steps` equal steps; and V1–V4 alone shifted up by up to 10% (dz = +0.10), in the
/// same number of steps (clinically common high placement of the precordial leads).
#include "coords/electrodes.h"

#include <string>
#include <vector>

namespace ecgtwin::coords {

struct PerturbOptions {
  int steps = 1;         ///< steps per direction (≥ 1): step k moves by k/steps of the maximum
  double si = 0.20;      ///< largest |dz| of the SI perturbation (fraction of torso height)
  double circ = 0.10;    ///< largest |dphi| of the circumferential one (phi units, 1 = 180°)
  double v1v4_up = 0.10; ///< largest dz of the V1–V4 upward shift
  /// Only these electrodes are moved (the others keep their reference position in every
  /// set); empty = all. Names must be known electrodes (UsageError otherwise).
  std::vector<std::string> only;
  /// An electrode whose perturbed z leaves the closed band [0, 1] (R and L near the
  /// shoulders under +20% SI, F low on the abdomen under -20%): true = placed at the band
  /// end (z clamped to clip_margin or 1 - clip_margin, just inside the lowest / highest
  /// closed section, phi as perturbed) with a warning naming it; false = refused.
  bool clip = true;
  double clip_margin = 1e-3;
};

/// One perturbation: a UTC offset applied to some or all electrodes.
struct Perturbation {
  std::string id;                 ///< e.g. "si+0.200", "circ-0.050", "v1v4up+0.100"
  double dz = 0, dphi = 0;
  std::vector<std::string> moved; ///< the electrodes it moves; empty = all
};

/// The 5·steps perturbations, in the order si+, si-, circ+, circ-, v1v4up, each by
/// increasing size. Throws UsageError if steps < 1.
std::vector<Perturbation> study_perturbations(const PerturbOptions& options);

/// One perturbed electrode set and how far each electrode moved on the skin.
struct PerturbedSet {
  Perturbation perturbation;
  std::vector<Placed> electrodes;    ///< same order as the reference
  std::vector<double> displacement;  ///< mm, |xyz - reference xyz| per electrode
  std::vector<bool> clipped;         ///< per electrode: its z was clamped to the band
  std::vector<std::string> warnings; ///< one per clipped electrode, naming it
};

/// Places the reference sites moved by one perturbation (phi wraps around; z clamped to
/// [margin, 1 - margin] with a warning when `clip`). Throws AlgorithmError naming the electrode and the
/// perturbation if one falls off the torso (z outside [0, 1] without `clip`, or a ray that
/// misses the skin).
PerturbedSet perturb(const SkinPlacer& placer, const std::vector<Site>& sites,
                     const std::vector<Placed>& reference, const Perturbation& p,
                     const std::vector<std::string>& only = {}, bool clip = false,
                     double margin = 1e-3);

} // namespace ecgtwin::coords
