#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, runs the default experiment and
# writes its trace, summary and plots to $FEL_OUT (default: out/demo).
set -euo pipefail
source "$(dirname "$0")/env.sh"
EXP="${1:-${FEL_ROOT}/config/experiments/noguchi_3_3_fb_only.yaml}"
OUT="${FEL_OUT:-${FEL_ROOT}/out/demo}"
"${FEL_ROOT}/scripts/build.sh"
"${FEL_BUILD}/fel_sim" run "${EXP}" --out "${OUT}" --theta
/usr/bin/python3 "${FEL_ROOT}/scripts/plot_trace.py" "${OUT}/trace.csv" --out "${OUT}"
echo "main: results in ${OUT} (trace.csv, summary.json, tracking.png)"
