#!/usr/bin/env bash
# Installs missing Debian packages, configures and builds everything (library, fel_sim, nodes,
# nodelets, tests) into $FEL_BUILD (default: build/).
set -euo pipefail
source "$(dirname "$0")/env.sh"
"${FEL_ROOT}/scripts/install_deps.sh"
cmake -S "${FEL_ROOT}" -B "${FEL_BUILD}" -DCMAKE_BUILD_TYPE=RelWithDebInfo >"${FEL_BUILD}.cmake.log" 2>&1 \
  || { cat "${FEL_BUILD}.cmake.log"; exit 1; }
make -C "${FEL_BUILD}" -j"${FEL_JOBS}" all tests 2>&1 | grep -vE '^(make|\[ *[0-9]+%\] (Building|Linking|Built|Generating))' || true
test "${PIPESTATUS[0]}" -eq 0
# catkin caches the devel environment (PYTHONPATH, ...) at configure time and keeps only paths
# that exist then. On a fresh clone devel/lib/python3/dist-packages (the generated Python
# messages) does not exist before the first build, so the rostest nodes could not import
# feedback_error_learning.msg. Re-configuring after the build refreshes that cache.
cmake -S "${FEL_ROOT}" -B "${FEL_BUILD}" >>"${FEL_BUILD}.cmake.log" 2>&1 \
  || { cat "${FEL_BUILD}.cmake.log"; exit 1; }
grep -q "dist-packages" "${FEL_BUILD}/catkin_generated/setup_cached.sh" \
  || { echo "build: the devel environment has no Python path for the generated messages"; exit 1; }
