#!/bin/bash
# Screenshot of rviz (rviz/sigma.rviz) showing the simulator, made headless under Xvfb.
#
#   scripts/rviz_screenshot.sh [OUT.png]          default OUT: docs/rviz_sim.png
#
# Starts, on a free X display and a private ROS master port (so it never disturbs another
# roscore): Xvfb, `roslaunch sigma_robot sim.launch world:=$WORLD headless:=true`, rviz with
# sigma.rviz; drives the robot with cmd_vel for $DRIVE_SECONDS, grabs the screen with
# `xwd | convert` and writes OUT atomically. Everything it started is stopped on exit, also on
# error, Ctrl-C or the overall timeout.
# Environment (defaults): WORLD=office  DRIVE_SECONDS=10  LINEAR=0.3 [m/s]  ANGULAR=0.15 [rad/s]
#   TIMEOUT=150 [s] overall  SIZE=1280x800  LAUNCH="sim.launch world:=$WORLD headless:=true"
#   (LAUNCH is any `roslaunch sigma_robot` argument list that publishes the camera topics).
#   SLAM=1: also run the pipeline with sigma_slam (sim.launch pipeline:=true + pipeline.launch
#   slam:=true into the same manager), so that the screenshot shows its map and landmarks.
# Needs a built workspace: sources $PKG/.ws/devel/setup.bash unless sigma_robot is on the
# ROS package path already.
set -u
PKG="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="${1:-$PKG/docs/rviz_sim.png}"
WORLD="${WORLD:-office}"
DRIVE_SECONDS="${DRIVE_SECONDS:-10}"
LINEAR="${LINEAR:-0.3}"
ANGULAR="${ANGULAR:-0.15}"
TIMEOUT="${TIMEOUT:-150}"
SIZE="${SIZE:-1280x800}"
SLAM="${SLAM:-0}"
if [ "$SLAM" = 1 ]; then
  LAUNCH="${LAUNCH:-sim.launch world:=$WORLD headless:=true pipeline:=true}"
else
  LAUNCH="${LAUNCH:-sim.launch world:=$WORLD headless:=true}"
fi

export PATH=/usr/bin:$PATH ROS_HOSTNAME=localhost
export ROS_HOME="${ROS_HOME:-$PKG/.ros}"
mkdir -p "$ROS_HOME" || { echo "rviz_screenshot: cannot create ROS_HOME $ROS_HOME" >&2; exit 1; }
if ! rospack find sigma_robot >/dev/null 2>&1; then
  if [ -f "$PKG/.ws/devel/setup.bash" ]; then
    source "$PKG/.ws/devel/setup.bash"
  else
    echo "rviz_screenshot: sigma_robot is not built (run 'make build' first)" >&2; exit 1
  fi
fi
for tool in Xvfb xwd convert rviz roslaunch rostopic; do
  command -v $tool >/dev/null || { echo "rviz_screenshot: '$tool' not found (scripts/install_deps.sh)" >&2; exit 1; }
done
LAUNCH_FILE="${LAUNCH%% *}"
if [ ! -f "$(rospack find sigma_robot)/launch/$LAUNCH_FILE" ]; then
  echo "rviz_screenshot: launch/$LAUNCH_FILE does not exist" >&2; exit 1
fi

PIDS=()
LOG="$(mktemp -d /tmp/rviz_screenshot.XXXXXX)"
cleanup() {
  trap - EXIT INT TERM
  # newest first: rostopic, rviz, roslaunch (SIGINT lets it stop its nodes), Xvfb
  for (( i=${#PIDS[@]}-1; i>=0; i-- )); do kill -INT "${PIDS[i]}" 2>/dev/null; done
  for _ in $(seq 50); do
    alive=0; for p in "${PIDS[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && break; sleep 0.2
  done
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done
  [ -n "${WATCHDOG:-}" ] && kill "$WATCHDOG" 2>/dev/null
  rm -f "$OUT.tmp.png"
}
trap cleanup EXIT
trap 'echo "rviz_screenshot: interrupted" >&2; exit 130' INT TERM
fail() { echo "rviz_screenshot: $*" >&2; echo "logs in $LOG" >&2; exit 1; }
( sleep "$TIMEOUT"; echo "rviz_screenshot: timeout after ${TIMEOUT}s" >&2; kill -TERM $$ ) &
WATCHDOG=$!

# Free X display and master port.
for n in $(seq 99 140); do [ -e /tmp/.X$n-lock ] || [ -e /tmp/.X11-unix/X$n ] || { DISP=$n; break; }; done
[ -n "${DISP:-}" ] || fail "no free X display between :99 and :140"
PORT=$(( 12000 + ($$ % 2000) ))
export ROS_MASTER_URI=http://localhost:$PORT DISPLAY=:$DISP

Xvfb :$DISP -screen 0 ${SIZE}x24 -nolisten tcp >"$LOG/xvfb.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [ -e /tmp/.X11-unix/X$DISP ] && break; sleep 0.1; done
[ -e /tmp/.X11-unix/X$DISP ] || fail "Xvfb did not start on :$DISP"

echo "rviz_screenshot: roslaunch sigma_robot $LAUNCH (master port $PORT, display :$DISP)"
roslaunch -p $PORT sigma_robot $LAUNCH >"$LOG/launch.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
rostopic list >/dev/null 2>&1 || fail "ROS master did not start (see $LOG/launch.log)"
timeout 60 rostopic echo -n 1 /stereo/left/image_raw/header >/dev/null 2>&1 ||
  fail "no image on /stereo/left/image_raw within 60 s (see $LOG/launch.log)"

if [ "$SLAM" = 1 ]; then
  roslaunch sigma_robot pipeline.launch start_manager:=false features:=false vo:=false \
    slam:=true >"$LOG/slam.log" 2>&1 &
  PIDS+=($!)
fi

# The world's start pose places the ground truth (frame world) in odom (see rviz.launch).
START="$(sed -n 's/^start:[[:space:]]*\[\(.*\)\].*/\1/p' "$PKG/worlds/$WORLD.yaml" 2>/dev/null | tr -d ' ')"
WORLD_TF=()
if [ -n "$START" ] && [ "${LAUNCH_FILE}" = sim.launch ]; then
  IFS=, read -r SX SY SYAW <<<"$START"
  WORLD_TF=(world_tf:=true start_x:=$SX start_y:=$SY start_yaw_deg:=${SYAW:-0})
fi
roslaunch sigma_robot rviz.launch "${WORLD_TF[@]}" >"$LOG/rviz.log" 2>&1 &
RVIZ=$!
PIDS+=($RVIZ)
sleep 8
kill -0 $RVIZ 2>/dev/null || fail "rviz exited (see $LOG/rviz.log)"

echo "rviz_screenshot: driving for ${DRIVE_SECONDS}s (v=$LINEAR m/s, w=$ANGULAR rad/s)"
rostopic pub -r 10 /cmd_vel geometry_msgs/Twist \
  "{linear: {x: $LINEAR, y: 0, z: 0}, angular: {x: 0, y: 0, z: $ANGULAR}}" >/dev/null 2>&1 &
PUB=$!
PIDS+=($PUB)
sleep "$DRIVE_SECONDS"
kill -INT $PUB 2>/dev/null
sleep 2

mkdir -p "$(dirname "$OUT")"
xwd -root -silent -display :$DISP | convert xwd:- "$OUT.tmp.png" || fail "screen grab failed"
# A blank screen (rviz not drawing) has no contrast.
SD=$(convert "$OUT.tmp.png" -colorspace Gray -format "%[fx:standard_deviation]" info:)
awk -v s="$SD" 'BEGIN { exit !(s > 0.02) }' || fail "screenshot is blank (grey std $SD)"
mv -f "$OUT.tmp.png" "$OUT"
echo "rviz_screenshot: wrote $OUT ($(identify -format '%wx%h' "$OUT"), grey std $SD)"
