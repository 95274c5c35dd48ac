#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, runs demo.launch (two
# experiments side by side as ROS node graphs in lockstep, each recorded to a bag; the launch
# ends by itself at the horizon) with rviz showing both (on $DISPLAY, or under Xvfb when there is
# no display), takes a screenshot of rviz at the end, then turns each bag into a trace CSV and
# PNG figures and draws the comparison of the two runs.
# Outputs in $FEL_OUT (default: out/demo): rviz.png; a/ and b/ with trace.csv, summary.json, the
# bag, bag_trace.csv and the figures; comparison.png. Extra arguments go to roslaunch (e.g.
# nodelets:=true, exp_a:=noguchi_3_3_alpha3). FEL_RVIZ=0: no rviz, no screenshot.
set -euo pipefail
source "$(dirname "$0")/env.sh"
OUT="${FEL_OUT:-${FEL_ROOT}/out/demo}"
"${FEL_ROOT}/scripts/build.sh"
# shellcheck disable=SC1091
set +u; source "${FEL_BUILD}/devel/setup.bash"; set -u
# A private master port, so that the demo never joins another roscore on this machine.
PORT="${FEL_ROS_PORT:-$((20000 + RANDOM % 20000))}"
export ROS_MASTER_URI="http://127.0.0.1:${PORT}"
# ROS 1 has no authentication: keep the demo's master and nodes on loopback (every node then
# advertises and listens on 127.0.0.1 only). Set ROS_IP yourself to show the demo elsewhere.
export ROS_IP="${ROS_IP:-127.0.0.1}"
unset ROS_HOSTNAME
rm -rf "${OUT}"
mkdir -p "${OUT}"

RVIZ_ARGS=()
XVFB_PID=""
cleanup() { [ -n "${XVFB_PID}" ] && kill "${XVFB_PID}" 2>/dev/null || true; }
trap cleanup EXIT
if [ "${FEL_RVIZ:-1}" != "0" ]; then
  if [ -z "${DISPLAY:-}" ] && command -v Xvfb >/dev/null; then
    # Xvfb picks a free display number and writes it to fd 3 once it accepts clients.
    dispfile="$(mktemp)"
    Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp -noreset 3>"${dispfile}" >/dev/null 2>&1 &
    XVFB_PID=$!
    for _ in $(seq 100); do [ -s "${dispfile}" ] && break; sleep 0.1; done
    [ -s "${dispfile}" ] && export DISPLAY=":$(head -1 "${dispfile}")"
    rm -f "${dispfile}"
  fi
  if [ -n "${DISPLAY:-}" ]; then
    RVIZ_ARGS=(rviz:=true screenshot:="${OUT}/rviz.png")
  else
    echo "main: no display and no Xvfb: running without rviz"
  fi
fi

roslaunch -p "${PORT}" feedback_error_learning demo.launch out:="${OUT}" "${RVIZ_ARGS[@]}" "$@"
for ns in a b; do
  bag=$(ls "${OUT}/${ns}"/*.bag)
  /usr/bin/python3 "${FEL_ROOT}/scripts/bag_to_csv.py" "${bag}" --out "${OUT}/${ns}/bag_trace.csv" --decimation 10 --theta
  /usr/bin/python3 "${FEL_ROOT}/scripts/plot_trace.py" "${OUT}/${ns}/bag_trace.csv" --out "${OUT}/${ns}" \
    --experiment "${OUT}/${ns}/summary.json" --fel-sim "${FEL_BUILD}/fel_sim" --title "${ns}: $(basename "${bag}" .bag)"
done
/usr/bin/python3 "${FEL_ROOT}/scripts/plot_trace.py" "${OUT}/a/bag_trace.csv" --compare "${OUT}/b/bag_trace.csv" \
  --experiment "${OUT}/a/summary.json" --fel-sim "${FEL_BUILD}/fel_sim" --out "${OUT}" \
  --labels "a: $(basename "$(ls "${OUT}"/a/*.bag)" .bag),b: $(basename "$(ls "${OUT}"/b/*.bag)" .bag)" --title demo \
  --only comparison >/dev/null
echo "main: results in ${OUT}/a and ${OUT}/b (trace.csv and summary.json from the recorder, the bag, bag_trace.csv and PNG figures from the bag)"
echo "main: comparison of the two runs: ${OUT}/comparison.png"
if [ -f "${OUT}/rviz.png" ]; then echo "main: rviz screenshot: ${OUT}/rviz.png"; fi
