#!/usr/bin/env bash
# sim_bench.sh - simulator benchmarks, one JSON object per line (devel space sourced):
#   stereo render rate at 320x240 and 640x480 (wall clock and CPU time), and sim_record's
#   end-to-end throughput (render + bag writing) on a 5 m piece of the office.
set -euo pipefail
rosrun sigma_robot sim_render_bench "$(rospack find sigma_robot)/worlds/office.yaml" 300
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '4,3\n9,3\n' > "$tmp/path.csv"
for res in 320x240 640x480; do
  line=$(rosrun sigma_robot sim_record --world office --path "$tmp/path.csv" --out "$tmp/b.bag" \
         --resolution "$res" --seed 0)
  echo "{\"bench\": \"sim_record\", \"resolution\": \"$res\", \"result\": $line}"
done
