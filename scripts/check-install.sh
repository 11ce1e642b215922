#!/usr/bin/env bash
# `make check-install`: installs the workspace (catkin_make install into install/), then builds and
# runs a package outside the workspace (scripts/install_consumer) against the install space alone.
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
install_dir="${INSTALL_DIR:-$root/install}"
build_dir="$1"
shift
catkin_make "$@" install -DCMAKE_INSTALL_PREFIX="$install_dir"
consumer_build="$(mktemp -d)"
trap 'rm -rf "$consumer_build"' EXIT
# Only the install space: no devel space, no source tree on any path.
env -u ROS_PACKAGE_PATH -u CMAKE_PREFIX_PATH -u LD_LIBRARY_PATH -u PKG_CONFIG_PATH bash -c "
  set -eo pipefail
  source '$install_dir/setup.bash'
  cmake -S '$root/scripts/install_consumer' -B '$consumer_build' -DCMAKE_BUILD_TYPE=Release \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 > '$consumer_build/cmake.log' || { cat '$consumer_build/cmake.log'; exit 1; }
  cmake --build '$consumer_build' -j2
  '$consumer_build/install_consumer' '$install_dir/share/ftncfm_contrast/data'
"
echo "[check-install] catkin_make install and the install-space consumer passed ($install_dir)"
