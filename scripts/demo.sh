#!/usr/bin/env bash
# demo.sh - the `make demo` task (run with the devel space sourced, cwd = the repository root).
# For now: the simulator drives the robot through the office tour (worlds/paths/office_tour.csv)
# in simulated time and records everything it publishes to out/demo.bag (+ out/demo.gt.tum),
# then prints per-topic message counts and rates.
set -euo pipefail
mkdir -p out
echo "demo: recording the office tour with the simulator (sim_record, seed 0) ..."
rosrun sigma_robot sim_record --world office --path worlds/paths/office_tour.csv \
  --out out/demo.bag --seed 0
/usr/bin/python3 - out/demo.bag <<'PY'
import sys
import rosbag
path = sys.argv[1]
with rosbag.Bag(path) as bag:
    info = bag.get_type_and_topic_info().topics
    stamps = {}
    for topic, msg, t in bag.read_messages():
        s = stamps.setdefault(topic, [t.to_sec(), t.to_sec()])
        s[1] = t.to_sec()
    dur = bag.get_end_time() - bag.get_start_time()
    print("demo: %s: %.1f s of simulated time, %d messages" % (path, dur, bag.get_message_count()))
    print("  %-28s %-24s %7s %9s" % ("topic", "type", "count", "rate_hz"))
    for topic in sorted(info):
        ti = info[topic]
        t0, t1 = stamps.get(topic, (0, 0))
        rate = (ti.message_count - 1) / (t1 - t0) if ti.message_count > 1 and t1 > t0 else 0.0
        print("  %-28s %-24s %7d %9.2f" % (topic, ti.msg_type, ti.message_count, rate))
PY
echo "demo: outputs: out/demo.bag (stereo images, camera_info, odom, tf, ground truth),"
echo "      out/demo.gt.tum (true left-camera poses, TUM format, one per stereo frame)"
