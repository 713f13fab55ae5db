#pragma once
/// `ecgtwin anatomy`: the sample heart–torso model, deterministic from (preset, seed).
/// Pipeline: analytic labelled domain (torso_geometry.h) -> CGAL Mesh_3 -> sliver
/// removal -> skin layer -> transmural Laplace -> endocardial layer -> rule-based fibres
/// -> stimuli, landmarks and the sidecar. Formats and every dimension: docs/anatomy.md.
#include "anatomy/torso_geometry.h"
#include "core/mesh.h"

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace ecgtwin::anatomy {

/// Mesh resolution of a preset (sizes are CGAL size bounds: radius of surface Delaunay
/// balls and of cell circumspheres, mm; the resulting mean edges are in the sidecar).
struct AnatomyPreset {
  std::string name;
  double heart_size = 5;      ///< inside the heart
  double torso_size = 50;     ///< far from the heart
  double ramp = 20;           ///< mm from the heart surface over which the size grows
  double facet_distance = 4;  ///< surface approximation bound, mm
  double bone_size = 50;      ///< upper bound within 4 mm of bone
  bool conforming_fat = true;  ///< fat layer meshed as a subdomain (else tagged by tet centroid)
  bool conforming_bone = true; ///< bones meshed as subdomains (else tagged by tet centroid)
  double blood_growth = 0;     ///< size growth per mm of depth beyond heart_size inside the blood pools
  double surface_heart_size = 0; ///< heart_size with --heart-surface (thinner real walls); 0 = heart_size
  double surface_ramp = 0;     ///< ramp with --heart-surface; 0 = ramp
  /// conforming_fat with --heart-surface: a smooth fat/torso interface, so that the halo
  /// carve (remesh/carve.h) keeps the torso cells next to the fat (docs/anatomy.md).
  bool surface_conforming_fat = false;
  /// Skin thickness, mm: > 0 makes the skin a prism layer (skin_layer.h) extruded from
  /// the meshed skin/fat interface to the outer surface; 0 (every preset's default, see
  /// docs/anatomy.md) keeps the skin as the outermost tet layer of the skin+fat subdomain.
  double skin = 0;
  /// The fat as a second prism layer (from the fat/torso interface to the skin) instead
  /// of a Mesh_3 subdomain: far fewer tets on coarse presets (tiny).
  bool fat_prisms = false;
  /// Size bound (mm) within 6 mm of Mesh_3's outer boundary (the skin/fat or fat/torso
  /// interface), where the prism layers are extruded: bounds their triangles, and so the
  /// skin thickness that keeps 10 deg; 0 = none.
  double boundary_size = 0;
  double blood_cap = 2;        ///< the blood-pool size is at most blood_cap x heart_size
};

/// "micro" (tests only), "tiny", "small", "paper"; throws UsageError otherwise.
AnatomyPreset preset_by_name(const std::string& name);

/// The dimensions a preset is generated with: if preset.skin > 0, `d` with skin =
/// preset.skin and the fat thickness changed so that skin + fat keeps its thickness.
TorsoDims preset_dims(const AnatomyPreset& preset, TorsoDims d);

/// The moves of the study's heart variants the torso fit makes room for (with
/// --heart-surface): translations along the torso's RL (x), PA (y) and SI (z) axes by up to
/// ± the given mm, rotations by up to ± rotate_deg about the heart's long axis, its RV
/// direction and their normal through the heart's vertex centroid, scaling by 1 ± scale
/// about that centroid. Zeros (the default) make no room; `ecgtwin anatomy` passes the
/// study plan's half-widths (cohort::CohortBounds: 30, 10, 30 mm, 10 deg, 0.1).
struct VariantEnvelope {
  double translate_rl = 0, translate_pa = 0, translate_si = 0; ///< mm
  double rotate_deg = 0;                                       ///< deg, about each of the 3 axes
  double scale = 0;                                            ///< relative
  /// mm every moved heart vertex keeps from fat, skin and the outside (the tissues the halo
  /// keeps; bone becomes halo); < 0: 3 x the preset's heart size, an upper bound of the
  /// halo's default clearance (twice the heart surface's mean edge).
  double clearance = -1;
  bool empty() const {
    return translate_rl == 0 && translate_pa == 0 && translate_si == 0 && rotate_deg == 0 && scale == 0;
  }
};

struct AnatomyOptions {
  AnatomyPreset preset = preset_by_name("tiny");
  TorsoDims dims;                  ///< the anatomy (defaults: docs/anatomy.md)
  unsigned long long seed = 0;     ///< seeds CGAL's random generators
  double endo_fraction = 0.1;      ///< endocardial layer: phi below this (plus face-adjacent)
  double site_radius = 5;          ///< mm, radius of each stimulus site
  /// A real biventricular surface (heart_surface.h) replacing the analytic heart; "" = analytic.
  /// After dims.heart_scale it must lie in the adult range (AdultHeartRange), else
  /// AlgorithmError naming the file and the measure.
  std::string heart_surface;
  /// With heart_surface: scale the torso and its organs (scale_torso) by the smallest
  /// factor in [1, max_torso_scale] (steps of 0.01) at which every vertex of the placed
  /// heart keeps heart_margin mm from bone, fat, skin and the outside. false: the adult
  /// default torso, refused if the heart does not fit.
  bool fit_torso = true;
  double heart_margin = 3;         ///< mm
  double max_torso_scale = 1.6;
  /// With fit_torso: the fitted torso also clears every moved heart of the envelope.
  VariantEnvelope variants;
  std::function<void(const std::string&)> progress; ///< optional log lines
};

struct Anatomy {
  TetMesh mesh;              ///< tags, fibres, sheets, point_data "transmural"
  nlohmann::json sidecar;    ///< model.json
  nlohmann::json stimuli;    ///< stimuli.json
  nlohmann::json landmarks;  ///< landmarks.json
};

/// Throws AlgorithmError if the heart does not fit in the torso (names the point), and
/// FormatError/IoError for a bad heart surface (names the file).
Anatomy generate_anatomy(const AnatomyOptions& options);

/// Writes mesh_path (any volume format of write_mesh) and, beside it with the same
/// prefix, <prefix>.json, <prefix>_stimuli.json and <prefix>_landmarks.json; atomically.
void write_anatomy(const std::string& mesh_path, const Anatomy& anatomy);

} // namespace ecgtwin::anatomy
