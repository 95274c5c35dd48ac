#!/usr/bin/env bash
# One benchmark command: every speed figure of the package in one table (bench/run_all.py).
#   bash bench/run_all.sh [--quick] [--out bench/RESULTS.md] [--only realtime,engine]
# Builds what it needs first (scripts/build.sh: the package, bench_*, bench_ping_pong).
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/fel_sim ] || bash scripts/build.sh
source scripts/env.sh
# roslaunch and rosrun must find the package of this checkout
set +u  # catkin's setup scripts read unset variables
source build/devel/setup.bash
set -u
make -C build -j"$(nproc)" bench_engine bench_random_search bench_ping_pong fel_sim >/dev/null
make -C build -j"$(nproc)" bench_laws >/dev/null 2>&1 || echo "run_all: bench_laws not built (libbenchmark-dev?)"
exec /usr/bin/python3 bench/run_all.py "$@"
