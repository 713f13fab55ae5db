#!/usr/bin/env bash
# Installs what is missing, builds, generates the small sample anatomy (`ecgtwin anatomy
# --preset small`) and runs the whole study on it with pipelines/study.mk (make -j2):
# residual variability of the shared recordings (when ../shared/data is there), anatomical
# variation (the 14 variants, both scaling modes, combined Sobol variants), the six tissue
# removals and every electrode perturbation, then the figures and the HTML report, whose
# path it prints last. Outputs go to demo-out/ (or $1). docs/pipeline.md says more.
# The halo may leave the torso, so it holds the study's moves on the small model, and
# every variant's halo is remeshed at >= 12 deg minimum dihedral (remesh's default floor).
# Environment: ECGTWIN_EXE (binary; given, the build is skipped), ECGTWIN_SHARED (shared data, default ../shared),
# DEMO_JOBS (make -j, default 2), DEMO_MAKEFLAGS (extra make variables, e.g. "SOBOL=4"),
# DEMO_HALO_FLAGS (extra `halo` flags), DEMO_REMESH_FLAGS (extra `remesh` flags).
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
# The anatomical variation runs `halo` with the study's bounds (±30 mm, ±10°, ±10 %; the
# halo leaves the torso where the ball does); if it refuses the model, the study stops.
model="$out/small.vtu"; halo_flags="${DEMO_HALO_FLAGS:-}"; remesh_flags="${DEMO_REMESH_FLAGS:-}"
t_anatomy=$((SECONDS - start))
# The small model calibrated to the PTB-XL recording HR06004 (`ecgtwin calibrate`,
# docs/calibration.md): its fascicle sites and onsets, velocities and AP parameters.
cal="$root/meshes/small_HR06004"
# shellcheck disable=SC2086
make -f "$root/pipelines/study.mk" -j "${DEMO_JOBS:-2}" MODEL="$model" OUT="$out/study" \
     STIMULI="${cal}_stimuli.json" CV="${cal}_cv.json" AP="${cal}_ap.json" \
     ECGTWIN="$e" SHARED="$shared" HALO_FLAGS="$halo_flags" REMESH_FLAGS="$remesh_flags" ${DEMO_MAKEFLAGS:-} >"$out/study.log" 2>&1 || {
  tail -n 30 "$out/study.log" >&2; echo "demo: the study failed, log in $out/study.log" >&2; exit 1; }
t_total=$((SECONDS - start))
grep '^study:' "$out/study.log" | grep -v 'study: report' >&2 || true
echo "demo: model $model; anatomy ${t_anatomy} s, study $((t_total - t_anatomy)) s, total ${t_total} s (log $out/study.log)"
echo "demo: report $out/study/report/report.html"
