#!/usr/bin/env bash
# Morita 2022 Ch. 6 on our plant: the 19 x 7 sweep of the integrated method (eta x N_eps, Tables
# 6.1-6.4 layout, ~40 s on 2 cores), the update rule (fel_sim tune) on the printed tables and on
# our sweep, and a verification run with the parameters our sweep gives.
#   [E_MR=0.002] [T_SR=1.5] [SKIP_SWEEP=1] scripts/morita_ch6_sweep.sh [OUT_DIR]   (default out/morita_ch6)
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "${FEL_ROOT}"
FEL_SIM="${FEL_SIM:-${FEL_BUILD}/fel_sim}"
OUT="${1:-out/morita_ch6}"
E_MR="${E_MR:-0.002}"
T_SR="${T_SR:-1.5}"
LAW=compensator.laws.nn_integrated
ETAS=0.0002,0.0004,0.0006,0.0008,0.0010,0.0015,0.0020,0.0025,0.0030,0.0035,0.0040,0.0060,0.0080,0.0100,0.0120,0.0140,0.0160,0.0180,0.0200
if [ -z "${SKIP_SWEEP:-}" ]; then   # SKIP_SWEEP=1 reuses ${OUT}/sweep
  "${FEL_SIM}" sweep config/experiments/morita_5_2_load_step.yaml -q --x "${LAW}.eta=${ETAS}" \
    --y "${LAW}.n_epsilon=3,5,7,9,11,13,15" --out "${OUT}/sweep"
fi
echo "== update rule on the printed tables (row minima, as the thesis)"
for seg in "before 6_1 6_3" "after 6_2 6_4"; do
  set -- ${seg}
  echo "-- $1 the change"
  "${FEL_SIM}" tune --E "data/morita/table$2.csv" --T "data/morita/table$3.csv" --E-target "${E_MR}" \
    --T-target "${T_SR}" --json "${OUT}/tune_thesis_$1.json" | tail -1 || true
done
echo "== update rule on our sweep (every cell: our row minima all sit at N_eps = 15, rank-deficient)"
for seg in before after; do
  echo "-- ${seg} the change"
  if "${FEL_SIM}" tune --points all --E "${OUT}/sweep/max_e_last1s_${seg}_deg.csv" \
      --T "${OUT}/sweep/settling_time_${seg}.csv" --E-target "${E_MR}" --T-target "${T_SR}" \
      --json "${OUT}/tune_ours_${seg}.json" | tail -1; then
    read -r eta n < <(/usr/bin/python3 -c "import json; r=json.load(open('${OUT}/tune_ours_${seg}.json'))['result']; print(r['eta'], r['N_rounded'])")
    "${FEL_SIM}" run config/experiments/morita_5_2_load_step.yaml --set "${LAW}.eta=${eta}" \
      --set "${LAW}.n_epsilon=${n}" --out "${OUT}/verify_${seg}" | grep -E "settling_time_${seg}|max_e_last1s_${seg}"
  fi
done
