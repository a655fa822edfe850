#!/usr/bin/env bash
# kitti_bench.sh - ms per frame of the front end (SIFT stereo + VO) and of sigma-SLAM on the
# KITTI excerpt at its own 1226 x 370 (docs/robustness.md, KITTI). One JSON line each, tagged
# "bench": "kitti_vo" / "kitti_slam". The data: $SIGMA_KITTI_DATA or ../shared/data/kitti_excerpt_1
# beside the checkout (CC BY-NC-SA, not in the repository); skipped with a message without it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
data=${SIGMA_KITTI_DATA:-}
for c in "$data" "$root/../shared/data/kitti_excerpt_1" "$root/../../shared/data/kitti_excerpt_1"; do
  if [ -n "$c" ] && [ -f "$c/calib.txt" ]; then data=$c; break; fi
done
if [ -z "$data" ] || [ ! -f "$data/calib.txt" ]; then
  echo "kitti_bench: no KITTI excerpt (set SIGMA_KITTI_DATA); skipped" >&2
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
vo=$(rosrun sigma_robot vo_offline --folder "$data" --params "$root/params/kitti.yaml" \
       --out "$tmp/vo.tum" 2>/dev/null | grep '^{')
echo "{\"bench\": \"kitti_vo\", ${vo:1}"
slam=$(rosrun sigma_robot slam_offline --folder "$data" --params "$root/params/kitti.yaml" \
         --particles 50 --seed 1 --out-traj "$tmp/slam.tum" 2>/dev/null | grep '^{')
echo "{\"bench\": \"kitti_slam\", ${slam:1}"
