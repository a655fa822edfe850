#!/usr/bin/env bash
# install_deps.sh - the Debian 12 packages sigma_robot needs to build, test and run its demo.
# Idempotent: does nothing (and needs no network) when everything is installed.
#   scripts/install_deps.sh           install what is missing
#   scripts/install_deps.sh --check   list what is missing, exit 1 if anything is
set -euo pipefail

PKGS=(
  # toolchain
  build-essential cmake python3 python3-venv clang
  # ROS 1 from Debian (no /opt/ros); rosbash = rosrun, python3-rostest = rostest
  ros-desktop-dev ros-desktop-python-dev rosbash python3-rostest catkin-tools
  libgtest-dev googletest python3-nose
  libcamera-info-manager-dev libmove-base-msgs-dev python3-move-base-msgs
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  libcv-bridge-dev python3-cv-bridge libimage-transport-dev python3-tf2-geometry-msgs
  # algorithms
  libopencv-dev libeigen3-dev libceres-dev liboctomap-dev libompl-dev libnanoflann-dev
  libyaml-cpp-dev pybind11-dev python3-numpy python3-scipy python3-yaml
  libclang-rt-14-dev  # libFuzzer + ASan runtimes for clang (pomdp_reader_fuzz, src/pomdp)
  # textures for the simulator worlds and test images (OpenCV samples)
  opencv-doc
  # supervisor: speech (espeak-ng, aplay; sox checks the WAVs), FSA, the robot's web page and
  # its headless-browser test, task plots
  espeak-ng alsa-utils sox python3-transitions python3-tornado chromium chromium-driver
  python3-selenium python3-matplotlib
  # Haar/LBP face cascades (src/perception cascade face detector)
  opencv-data
  # headless rviz screenshots
  xvfb xauth libgl1-mesa-dri x11-apps imagemagick
)

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install_deps: all ${#PKGS[@]} packages present"
  exit 0
fi
if [ "${1:-}" = "--check" ]; then
  echo "install_deps: missing: ${missing[*]}"; exit 1
fi
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
echo "install_deps: installing ${#missing[@]} packages: ${missing[*]}"
$SUDO apt-get update -qq
log="${TMPDIR:-/tmp}/sigma_robot-apt.log"
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >"$log" 2>&1 || {
  tail -30 "$log" >&2; echo "install_deps: apt-get install failed (log: $log)" >&2; exit 1; }
echo "install_deps: done"
