#!/usr/bin/env bash
# Installs the Debian 12 packages sea_target_geolocation needs to build, test and
# run (docs/architecture.md). Idempotent: packages already present are not reinstalled and apt is
# not touched at all when nothing is missing. Uses sudo only when not root.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake pkg-config git libgtest-dev libgmock-dev libbenchmark-dev
  # fuzzing: clang with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
  # core libraries
  libeigen3-dev libgeographiclib-dev geographiclib-tools libopencv-dev
  libyaml-cpp-dev libproj-dev proj-data proj-bin libcli11-dev
  # the tracker's optimal assignment (dlib's Hungarian method, header only)
  libdlib-dev
  # polygon unions of the area searched (GEOS's C API)
  libgeos-dev
  # Cursor-on-Target over TLS to TAK Server
  libssl-dev
  # MPEG-TS (KLV data streams of full-motion video, and its video decoded and converted)
  libavformat-dev libavcodec-dev libavutil-dev libswscale-dev
  # LCM (its pkg-config file needs glib's)
  liblcm-dev liblcm-bin libglib2.0-dev
  # ROS 1 from Debian (not /opt/ros)
  catkin catkin-lint libroscpp-dev libnodeletlib-dev libnodeletlib-tools pluginlib-dev
  libtf2-ros-dev libtf2-eigen-dev libtf2-geometry-msgs-dev librosbag-dev libroslz4-dev libbz2-dev
  librostest-dev python3-rostest python3-roslaunch python3-rosmaster python3-rosbag rosout
  ros-message-generation ros-message-runtime ros-std-msgs ros-geometry-msgs
  ros-sensor-msgs ros-visualization-msgs ros-diagnostic-msgs
  libsensor-msgs-dev libvisualization-msgs-dev libdiagnostic-msgs-dev
  libdiagnostic-updater-dev libimage-transport-dev libcv-bridge-dev rviz
  # the ROS command-line tools the README uses (rosrun, rostopic, rosnode, rosservice,
  # rosmsg, rosparam, rospack, tf2_tools echo.py / view_frames.py) and rosdep (the lint test)
  rosbash rospack-tools python3-rostopic python3-rosnode python3-rosservice python3-rosmsg python3-rosparam
  python3-tf2-ros tf2-tools python3-rosdep2
  # the message classes of the topics we publish, for rostopic echo and Python nodes
  python3-std-msgs python3-geometry-msgs python3-sensor-msgs python3-visualization-msgs
  python3-diagnostic-msgs python3-tf2-msgs python3-rosgraph-msgs
  # tests, plots, headless rendering
  xvfb xauth python3-matplotlib python3-numpy python3-pil iproute2 time bc bsdextrautils
  # the crew's files checked as their readers read them: CoT events against their schema
  # (xmllint), GeoJSON through OGR (QGIS's reader, ogrinfo)
  libxml2-utils gdal-bin
  # bench/: instruction counts (callgrind), steady where this VM's times are not
  valgrind
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1; then
  SUDO=(sudo)
else
  echo "install_deps: not root and no sudo; install these packages: ${missing[*]}" >&2
  exit 1
fi

echo "install_deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -q
"${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
