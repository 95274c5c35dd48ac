#!/usr/bin/env bash
# Installs every Debian package feedback_error_learning needs to build, run and test.
# Idempotent: packages already installed are skipped. Run as root (or with sudo available).
set -euo pipefail

PKGS=(
  build-essential cmake ccache pkg-config git
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev
  catkin ros-base-dev ros-message-generation ros-std-msgs ros-std-srvs libstd-srvs-dev
  librosbag-dev librosbag-storage-dev python3-rosbag libtf2-ros-dev
  libdiagnostic-updater-dev libdynamic-reconfigure-config-init-mutex-dev
  libnodelet-dev libnodeletlib-dev libnodeletlib-tools pluginlib-dev libtopic-tools-dev
  python3-rostest python3-roslaunch python3-rosnode python3-rostopic python3-rosservice
  python3-rosmsg rosbash python3-catkin-pkg
  python3-rospy python3-roslib python3-rosunit python3-diagnostic-msgs python3-rosgraph-msgs python3-std-srvs python3-std-msgs
  python3-numpy python3-scipy python3-matplotlib python3-yaml
  libbenchmark-dev rt-tests
)

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PKGS[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
echo "install_deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
