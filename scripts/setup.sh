#!/usr/bin/env bash
# Set-up for a fresh Debian 12 machine: installs the Debian packages the project needs
# (idempotent; run as root or with sudo available), configures and builds everything in
# build/, then runs the main job on the bundled data (scripts/run_demo.sh).
#
#   bash scripts/setup.sh            # packages + build + demo
#   SKIP_APT=1 bash scripts/setup.sh # build + demo only (packages already there)
#   SKIP_DEMO=1 bash scripts/setup.sh
#   WITH_BASELINES=1 bash scripts/setup.sh  # also Open3D and libtorch for vote3deep_bench
#   WITHOUT_ROS=1 bash scripts/setup.sh     # no ROS 1 packages (the ROS node is then skipped)
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config git
  libpcl-dev libeigen3-dev libflann-dev
  libboost-dev libboost-program-options-dev
  nlohmann-json3-dev libpng-dev zlib1g-dev libembree-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  clang-format ccache
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib  # python/
  lintian  # the Debian packages' check (test deb_package)
)
# Debian's ROS 1 (roscpp 1.15): the optional ROS node in ros/, built and tested whenever these
# are installed (docs/ros.md).
if [ "${WITHOUT_ROS:-0}" != 1 ]; then
  PACKAGES+=(
    libroscpp-dev libsensor-msgs-dev libvisualization-msgs-dev libstd-msgs-dev
    libgeometry-msgs-dev libpcl-conversions-dev libnodeletlib-dev libnodeletlib-tools
    python3-genmsg python3-gencpp ros-std-msgs ros-geometry-msgs
    python3-rosmaster python3-roslaunch rosout
    libdiagnostic-updater-dev libdiagnostic-msgs-dev libdynamic-reconfigure-config-init-mutex-dev
    python3-dynamic-reconfigure libtf2-ros-dev
    python3-rosbag python3-rostopic rviz
    xvfb imagemagick x11-utils
  )
fi
if [ "${WITH_BASELINES:-0}" = 1 ]; then
  PACKAGES+=(libopen3d-dev libtorch-dev)
fi

if [ "${SKIP_APT:-0}" != 1 ]; then
  SUDO=""
  if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "== installing ${#missing[@]} Debian packages: ${missing[*]}"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
  else
    echo "== all ${#PACKAGES[@]} Debian packages present"
  fi
fi

JOBS="${JOBS:-$(nproc)}"
echo "== configuring and building (Release, -j${JOBS})"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"${JOBS}"

if [ "${SKIP_DEMO:-0}" != 1 ]; then
  bash scripts/run_demo.sh
fi
if [ -f build/ros/setup.bash ]; then
  echo "== ROS 1 node built: 'source build/ros/setup.bash' puts it on ROS's package path (README)"
fi
