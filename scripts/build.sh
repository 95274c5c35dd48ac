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
