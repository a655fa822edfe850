#!/usr/bin/env bash
# run_tests.sh WS CMAKE_ARGS JOBS [CTEST_ARGS...] - the catkin CI sequence (see shared ros1-on-debian.md §6):
# reconfigure with devel sourced, build the tests, run ctest, then catkin_test_results.
# Exits non-zero when any test fails (catkin_make run_tests alone would exit 0).
set -o pipefail
ws=$1; cmake_args=$2; jobs=$3
shift 3  # the rest goes to ctest (make test-fast: -E nosetests)
# shellcheck disable=SC1091
source "$ws/devel/setup.bash"
# shellcheck disable=SC2086
catkin_make -C "$ws" -j"$jobs" --force-cmake $cmake_args tests || { echo "building tests failed"; exit 1; }
rm -rf "$ws/build/test_results"
(cd "$ws/build" && ctest --output-on-failure -j"$jobs" "$@")
ctest_rc=$?
catkin_test_results "$ws/build/test_results"
results_rc=$?
[ $ctest_rc -eq 0 ] && [ $results_rc -eq 0 ]
