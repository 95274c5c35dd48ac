#!/usr/bin/env bash
# Installs every Debian package feedback_error_learning needs to build, run and test.
# Idempotent: packages already installed are skipped. Run as root (or with sudo available).
set -euo pipefail

PKGS=(
  build-essential cmake ccache pkg-config git
  libeigen3-dev libboost-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev
  catkin ros-base-dev ros-message-generation ros-std-msgs ros-std-srvs libstd-srvs-dev
  librosbag-dev librosbag-storage-dev python3-rosbag libtf2-ros-dev
  libdiagnostic-updater-dev libdynamic-reconfigure-config-init-mutex-dev
  libnodelet-dev libnodeletlib-dev libnodeletlib-tools pluginlib-dev libtopic-tools-dev
  python3-rostest python3-roslaunch python3-rosnode python3-rostopic python3-rosservice
  python3-rosmsg rosbash rospack-tools python3-rospkg python3-catkin-pkg catkin-tools
  python3-rospy python3-roslib python3-rosunit python3-diagnostic-msgs python3-rosgraph-msgs python3-std-srvs python3-std-msgs
  python3-numpy python3-scipy python3-matplotlib python3-yaml
  # visualisation and live tuning (issue #17): tf2, robot_state_publisher + URDFs, markers, the
  # rviz plugin, dynamic_reconfigure; rviz under Xvfb with Mesa's software OpenGL, screenshots
  libgeometry-msgs-dev libsensor-msgs-dev libvisualization-msgs-dev liburdf-dev
  python3-tf2-ros python3-geometry-msgs python3-sensor-msgs python3-visualization-msgs
  ros-robot-state-publisher rviz librviz-dev qtbase5-dev python3-dynamic-reconfigure python3-tf2-msgs python3-rosgraph
  xvfb x11-apps imagemagick libgl1-mesa-dri
  # studies on Slurm (issue #15): a one-node cluster for scripts/slurm/ and its test
  slurm-wlm munge
  # benchmarks (issue #12): Google Benchmark for bench_laws, cyclictest for bench/run_all.sh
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
