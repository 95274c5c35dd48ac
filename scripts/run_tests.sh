#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test (unit,
# reproduction, script cross-checks, rostest) and prints "N passed, N failed"; exits non-zero
# on any failure.
set -uo pipefail
source "$(dirname "$0")/env.sh"
"${FEL_ROOT}/scripts/build.sh" || { echo "0 passed, 1 failed"; exit 1; }
results="${FEL_BUILD}/test_results"
# Scratch files of the rostests live in the build, so that two checkouts can test at once.
export FEL_TEST_TMP="${FEL_TEST_TMP:-${FEL_BUILD}/test_tmp}"
mkdir -p "${FEL_TEST_TMP}"
rm -rf "${results}"
# catkin's run_tests runs every registered test and writes JUnit XML per test binary.
# -k: one broken test target must not keep the others from running. catkin's run_tests.py exits
# 0 for failing tests (they are counted from the XML below) and non-zero only when a test could
# not run or its result file is unreadable, so a make failure is a failure too.
make -k -C "${FEL_BUILD}" -j1 run_tests 2>&1 | tee "${FEL_BUILD}/run_tests.log" \
  | grep -E '^\[ *(RUN|OK|FAILED|PASSED) *\]|^\[==========\]|FAILURE|error:|Ran [0-9]+ test|^OK|^FAIL'
make_rc=${PIPESTATUS[0]}
/usr/bin/python3 "${FEL_ROOT}/scripts/count_results.py" "${results}"
count_rc=$?
if [ "${make_rc}" -ne 0 ]; then
  echo "run_tests: 'make run_tests' failed (exit ${make_rc}): a test target did not run cleanly, see ${FEL_BUILD}/run_tests.log"
  exit 1
fi
exit "${count_rc}"
