#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, runs demo.launch (two
# experiments side by side as ROS node graphs in lockstep, each recorded to a bag; the launch
# ends by itself at the horizon), then turns each bag into a trace CSV and PNG figures.
# Outputs in $FEL_OUT (default: out/demo): a/ and b/ with trace.csv, summary.json, the bag,
# bag_trace.csv and the figures. Extra arguments go to roslaunch (e.g. nodelets:=true).
set -euo pipefail
source "$(dirname "$0")/env.sh"
OUT="${FEL_OUT:-${FEL_ROOT}/out/demo}"
"${FEL_ROOT}/scripts/build.sh"
# shellcheck disable=SC1091
set +u; source "${FEL_BUILD}/devel/setup.bash"; set -u
# A private master port, so that the demo never joins another roscore on this machine.
PORT="${FEL_ROS_PORT:-$((20000 + RANDOM % 20000))}"
export ROS_MASTER_URI="http://localhost:${PORT}"
rm -rf "${OUT}"
mkdir -p "${OUT}"
roslaunch -p "${PORT}" feedback_error_learning demo.launch out:="${OUT}" "$@"
for ns in a b; do
  bag=$(ls "${OUT}/${ns}"/*.bag)
  /usr/bin/python3 "${FEL_ROOT}/scripts/bag_to_csv.py" "${bag}" --out "${OUT}/${ns}/bag_trace.csv" --decimation 10
  /usr/bin/python3 "${FEL_ROOT}/scripts/plot_trace.py" "${OUT}/${ns}/bag_trace.csv" --out "${OUT}/${ns}" --title "${ns}: $(basename "${bag}" .bag)"
done
echo "main: results in ${OUT}/a and ${OUT}/b (trace.csv and summary.json from the recorder, the bag, bag_trace.csv and PNG figures from the bag)"
