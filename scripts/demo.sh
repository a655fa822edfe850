#!/usr/bin/env bash
# demo.sh - the `make demo-mapping` task (run with the devel space sourced, cwd = the repository root).
# 1. The simulator drives the robot through the office tour (worlds/paths/office_tour.csv) in
#    simulated time and records everything it publishes to out/demo.bag (+ out/demo.gt.tum);
#    per-topic message counts and rates are printed.
# 2. sigma-SLAM maps the run from the bag (SIFT front end + visual odometry + RBPF, 100
#    particles): trajectory out/demo.slam.tum, map out/maps/demo/ (landmarks, grid, OctoMap).
# 3. The trajectory error against ground truth (evo ATE) and the grid's agreement with the
#    world's true grid are printed.
set -euo pipefail
# The tools of the devel space (rosrun would also work, but it searches the whole package
# folder, which holds the workspace .ws/ itself, and warns about the symlink loop).
BIN=$(catkin_find --first-only --libexec sigma_robot)
mkdir -p out
echo "demo: recording the office tour with the simulator (sim_record, seed 0) ..."
"$BIN"/sim_record --world office --path worlds/paths/office_tour.csv \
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
echo "demo: mapping the run with sigma-SLAM (slam_offline, 100 particles, mixture proposal) ..."
rm -rf out/maps/demo
mkdir -p out/maps
"$BIN"/slam_offline --bag out/demo.bag --particles 100 --proposal mixture --seed 0 \
  --out-traj out/demo.slam.tum --out-map out/maps/demo
echo "demo: sigma-SLAM trajectory error against ground truth (evo_ape tum -a):"
/usr/bin/python3 - <<'PY'
import sys
sys.path.insert(0, 'src')
from sigma_robot import evaluation
ate = evaluation.evo_ape('out/demo.gt.tum', 'out/demo.slam.tum', align=True)
print('  path %.1f m, ATE rmse %.3f m, max %.3f m'
      % (evaluation.path_length('out/demo.gt.tum'), ate['rmse'], ate['max']))
PY
echo "demo: saved map against the world's true occupancy grid:"
"$BIN"/slam_grid_check --map out/maps/demo --truth worlds/office_grid.yaml
echo "demo: outputs: out/demo.slam.tum (sigma-SLAM camera trajectory), out/maps/demo/ (map:"
echo "      landmarks.bin, map.yaml + map.pgm, octomap.bt; docs/map_format.md)"
