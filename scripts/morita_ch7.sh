#!/usr/bin/env bash
# Morita 2022 Ch. 7 (Tables 7.1/7.2): the peak error right after the load step to 10..50 J_M for
# the single NN1 (nn_integrated) and the negative / positive cascades; one fel_sim run each.
#   scripts/morita_ch7.sh [OUT_DIR] [--set key=value ...]   (default out/morita_ch7)
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "${FEL_ROOT}"
FEL_SIM="${FEL_SIM:-${FEL_BUILD}/fel_sim}"
OUT="${1:-out/morita_ch7}"
shift || true
printf "%-6s %-10s %14s %14s\n" load law peak_e_deg peak_u_ff_V
for r in 10 20 30 40 50; do
  v=$(/usr/bin/python3 -c "print(${r} * 2.25e-7)")
  for law in single negative positive; do
    case ${law} in
      single) args=(--set compensator.law=nn_integrated) ;;
      *) args=(--set compensator.law=nn_cascade --set compensator.laws.nn_cascade.form=${law}) ;;
    esac
    d="${OUT}/${r}JM_${law}"
    "${FEL_SIM}" run config/experiments/morita_7_cascade.yaml -q "${args[@]}" "$@" \
      --set "simulation.events=[{t: 15.0, plant_parameter: J_L, value: ${v}}]" --out "${d}"
    /usr/bin/python3 -c "
import json; m = json.load(open('${d}/summary.json'))['metrics']
print('%-6s %-10s %14.6g %14.6g' % ('${r}J_M', '${law}', m['peak_e_after_change_deg'], m['peak_u_ff_after_change']))"
  done
done
