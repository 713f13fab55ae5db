#!/usr/bin/env bash
# The reference chain of pipelines/study.mk on one model (utc, electrodes, eikonal,
# leadfield, ecg) into DIR, then the intervals and T polarities of its ECG
# (ecg_intervals.py) as JSON on stdout. Usage:
#   reference_chain.sh ECGTWIN MODEL.vtu DIR [STIMULI.json] [AP.json] [CV.json]
set -euo pipefail
e=$1 model=$2 dir=$3
stimuli=${4:-${model%.vtu}_stimuli.json} ap=${5:-} cv=${6:-}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$dir"
[[ -s $dir/utc.vtp ]] || "$e" utc "$model" -o "$dir/utc.vtp" -q
[[ -s $dir/electrodes.json ]] || "$e" electrodes "$dir/utc.vtp" -o "$dir/electrodes.json" -q
[[ -s $dir/lf.json ]] || OPENBLAS_NUM_THREADS=1 "$e" leadfield "$model" --electrodes "$dir/electrodes.json" -o "$dir/lf.json" -q
"$e" eikonal "$model" --stimuli "$stimuli" ${cv:+--cv "$cv"} --allow-unreached -o "$dir/activation_raw.vtu" -q
/usr/bin/python3 "$here/../../pipelines/fill_unreached.py" "$dir/activation_raw.vtu" -o "$dir/activation.vtu" 2>/dev/null
"$e" ecg --weights "$dir/lf.json" --activation "$dir/activation.vtu" ${ap:+--ap "$ap"} -o "$dir/ecg.csv" -q
/usr/bin/python3 "$here/ecg_intervals.py" "$dir/ecg.csv"
