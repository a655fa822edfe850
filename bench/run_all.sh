#!/usr/bin/env bash
# run_all.sh - every benchmark, one JSON object per line, appended to out/bench.jsonl.
# Called by `make bench` (devel space sourced, cwd = repository root). Speed is measured here,
# never in a test; compare numbers only within one run (ratios), the machine may be loaded.
#   BENCH_LONG=1 make bench   also runs the long ones (σSLAM 100/500 particles on the star
#                             pattern with the VO/standard/mixture comparison; the Perseus
#                             heuristics experiment over 10 seeds; more points on the
#                             scaling curves)
set -uo pipefail
mkdir -p out
out=out/bench.jsonl
fail=0
run() {  # run NAME CMD...: stream JSON lines into $out, tagged with the run's start time
  echo "bench: $1" >&2
  shift
  "$@" | tee -a "$out" || { echo "bench: FAILED: $*" >&2; fail=1; }
}
echo "{\"bench_run\": \"$(date -u +%FT%TZ)\", \"host_cores\": $(nproc)}" >> "$out"
run sim bash bench/sim_bench.sh
run features rosrun sigma_robot features_bench --frames 10
run odometry rosrun sigma_robot odometry_bench --frames 20
run mcl rosrun sigma_robot mcl_bench 30 1   # each case also on 1 thread (the baseline)
run slam_filter rosrun sigma_robot slam_filter_bench --frames 30
run perception rosrun sigma_robot perception_bench
run nav rosrun sigma_robot nav_bench 3 1
run kitti bash bench/kitti_bench.sh
run pomdp_speed /usr/bin/python3 bench/pomdp_speed.py --time-limit 60
if [ "${BENCH_LONG:-0}" = 1 ]; then
  run slam /usr/bin/python3 bench/slam_bench.py --record --particles 100,500 --compare
  run pomdp_heuristics /usr/bin/python3 bench/pomdp_heuristics.py
else
  run slam /usr/bin/python3 bench/slam_bench.py --record --particles 100
fi
# Scaling curves (issue 16) -> docs/perf_{image_size,particles,landmarks}.png (docs/performance.md)
run scaling /usr/bin/python3 bench/scaling_plots.py $([ "${BENCH_LONG:-0}" = 1 ] && echo --full)
echo "bench: results appended to $out" >&2
exit $fail
