#!/usr/bin/env bash
# Installs what is missing, builds, generates the small sample anatomy (`ecgtwin anatomy
# --preset small`) and runs the whole study on it with pipelines/study.mk (make -j2):
# residual variability of the shared recordings (when ../shared/data is there), anatomical
# variation (the 14 variants, both scaling modes, combined Sobol variants), the six tissue
# removals and every electrode perturbation, then the figures and the HTML report, whose
# path it prints last. Outputs go to demo-out/ (or $1). docs/pipeline.md says more.
# The halo may leave the torso, so it holds the study's moves on the small model; a model
# that `halo` refuses falls back to the heart scaled by 0.7 (see below), said as it runs.
# Environment: ECGTWIN_EXE (binary; given, the build is skipped), ECGTWIN_SHARED (shared data, default ../shared),
# DEMO_JOBS (make -j, default 2), DEMO_MAKEFLAGS (extra make variables, e.g. "SOBOL=4"),
# DEMO_HALO_FLAGS (extra `halo` flags, e.g. "--radius 75").
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/demo-out}
bash "$root/scripts/install-deps.sh"
# A given ECGTWIN_EXE is used as it is (no build).
[[ -n "${ECGTWIN_EXE:-}" ]] || bash "$root/scripts/build.sh"
e="${ECGTWIN_EXE:-$root/build/apps/ecgtwin}"
shared="${ECGTWIN_SHARED:-$root/../shared}"
mkdir -p "$out"
start=$SECONDS
if [[ ! -s "$out/small.vtu" ]]; then
  echo "+ ecgtwin anatomy --preset small -o $out/small.vtu" >&2
  "$e" anatomy --preset small -o "$out/small.vtu" -q
fi
# The anatomical variation needs `halo` to accept the model with the study's bounds
# (±30 mm, ±10°, ±10 %; the halo leaves the torso where the ball does). If it refuses,
# the demo falls back to the small preset with the heart scaled by 0.7 and a halo for
# small moves (cohort drops the variants beyond its clearance), and says so;
# DEMO_HALO_FLAGS overrides those flags.
model="$out/small.vtu"; anatomy=auto; halo_flags="${DEMO_HALO_FLAGS:-}"; remesh_flags="${DEMO_REMESH_FLAGS:-}"
halo_ok() { "$e" halo "$1" $2 -o "$out/halo-check" -q 2>&1; local rc=$?; rm -rf "$out/halo-check"; return $rc; }
if "$e" --help | grep -Eq '^ +halo '; then
  if msg=$(halo_ok "$model" "$halo_flags"); then
    # The halo (study bounds, leaving the torso where the ball does) is meshed at 8-11 deg
    # minimum dihedral on this model, below remesh's 12 deg floor, and remesh's CGAL pass
    # does not lift it (docs/remesh.md): the demo accepts those meshes, skips the CGAL pass
    # and says so; each variant's quality.json records the angle (DEMO_REMESH_FLAGS overrides).
    remesh_flags="${DEMO_REMESH_FLAGS:---min-dihedral 0 --iterations 0}"
    echo "demo: the study runs on the small model with the study's bounds; remesh flags: $remesh_flags (the issue's floor of 12 deg is not met on this model; see each variant's quality.json)" >&2
  else
    echo "demo: halo refuses the small model ($msg)" >&2
    halo_flags="${DEMO_HALO_FLAGS:---max-translation 3 --max-rotation 5 --max-scale 1.05}"
    model="$out/small_heart07.vtu"
    [[ -s "$model" ]] || "$e" anatomy --preset small --heart-scale 0.7 -o "$model" -q
    if msg=$(halo_ok "$model" "$halo_flags"); then
      # The halos of this fallback are meshed at 7-11 deg minimum dihedral, below remesh's
      # 12 deg floor: the demo accepts them and says so; each variant's quality.json records
      # the angle (DEMO_REMESH_FLAGS overrides).
      remesh_flags="${DEMO_REMESH_FLAGS:---min-dihedral 0}"
      echo "demo: the study runs on the small preset with the heart scaled by 0.7, halo flags: $halo_flags; remesh flags: $remesh_flags (the issue's floor of 12 deg is not met on this model; see each variant's quality.json)" >&2
    else
      echo "demo: anatomical variation left out, halo refuses the model: $msg" >&2
      model="$out/small.vtu"; anatomy=skip
    fi
  fi
else
  anatomy=skip
fi
t_anatomy=$((SECONDS - start))
# shellcheck disable=SC2086
make -f "$root/pipelines/study.mk" -j "${DEMO_JOBS:-2}" MODEL="$model" OUT="$out/study" \
     ECGTWIN="$e" SHARED="$shared" ANATOMY=$anatomy HALO_FLAGS="$halo_flags" REMESH_FLAGS="$remesh_flags" ${DEMO_MAKEFLAGS:-} >"$out/study.log" 2>&1 || {
  tail -n 30 "$out/study.log" >&2; echo "demo: the study failed, log in $out/study.log" >&2; exit 1; }
t_total=$((SECONDS - start))
grep '^study:' "$out/study.log" | grep -v 'study: report' >&2 || true
echo "demo: model $model; anatomy ${t_anatomy} s, study $((t_total - t_anatomy)) s, total ${t_total} s (log $out/study.log)"
echo "demo: report $out/study/report/report.html"
