#pragma once
/// Per-tissue conductivities (S/m) and the per-tet conductivity tensors built from them.
/// conductivity.json: {"units": "S/m", "tissues": {"lungs": 0.06, ...},
///                     "heart": {"intra_long": .., "intra_trans": .., "extra_long": .., "extra_trans": ..}}
#include "core/mesh.h"
#include "geometry/tag_table.h"

#include <map>
#include <string>
#include <vector>

namespace ecgtwin::forward {

struct Conductivities {
  std::map<std::string, double> tissue; ///< isotropic conductivity per tissue name, S/m
  /// Heart (myocardium, endocardium) intra- and extracellular, along and across fibres, S/m.
  /// Defaults: openCARP's defaults after Clerc (1976).
  double intra_long = 0.174, intra_trans = 0.019, extra_long = 0.625, extra_trans = 0.236;
};

/// A named table: "study-a" (blood 0.66, lungs 0.06, torso 0.25, ...) or "study-b"
/// (blood 0.7, lungs 0.0389, torso 0.22, ...), the two tables of the study (Zappon et
/// al.); bone 0.006, liver 0.35, fat 0.037, skin 0.01, atria 0.0537 in both. "halo" gets
/// the torso value. Throws UsageError on an unknown name.
Conductivities conductivity_table(const std::string& name);
/// Reads conductivity.json. A partial table merges: the tissues and heart values given
/// there override `base`, the others keep base's values. Strict: FormatError naming the
/// file and key path on an unknown key or tissue (with the nearest valid name), a
/// non-number, a non-finite value or one <= 0. Valid tissue names are those of `base`
/// and `known` (e.g. the tag table's tissues).
Conductivities read_conductivities(const std::string& path, Conductivities base,
                                   const std::vector<std::string>& known = {});
void write_conductivities(const std::string& path, const Conductivities& c);

/// Gives each named tissue the torso conductivity (the study's inhomogeneity removals).
/// Throws UsageError for a heart-muscle tissue or a name without a conductivity (a
/// misspelling or a group such as "blood", which would otherwise remove nothing).
void remove_tissues(Conductivities& c, const std::vector<std::string>& names);

/// Which part of the heart's conductivity a tensor field uses.
enum class HeartPart { bulk, intra };

/// Per-tet 3x3 tensors, row-major 9 values per tet (#T by 9). Heart tets (myocardium,
/// endocardium) get sigma_i + sigma_e (bulk) or sigma_i alone (intra) along the tet's
/// fibre; with HeartPart::intra every non-heart tet gets 0. Throws AlgorithmError naming
/// the tag when a tet's tissue has no conductivity, FormatError when heart tets have no
/// fibres.
Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>
conductivity_tensors(const TetMesh& mesh, const TagTable& tags, const Conductivities& c,
                     HeartPart part = HeartPart::bulk);
/// As conductivity_tensors, into S (resized to #T by 9: an S of that size keeps its
/// memory, so a second field reuses the first's pages instead of touching new ones).
void fill_conductivity_tensors(const TetMesh& mesh, const TagTable& tags, const Conductivities& c, HeartPart part,
                               Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>& S);

} // namespace ecgtwin::forward
