#!/usr/bin/env bash
# Runs a command with Debian's python3 first on PATH (ROS tools need it, a pyenv shim breaks them)
# and, once the workspace is built, inside its devel space.
set -eo pipefail
export PYENV_VERSION=system
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
# A master started from here (roslaunch, rostest) and every node listen on loopback only unless told
# otherwise: set ROS_IP or ROS_HOSTNAME to this machine's address to spread nodes over machines
# (docs/machines.md). rosmaster and roscpp bind 127.0.0.1 when the host is named localhost.
if [ -z "${ROS_IP:-}" ] && [ -z "${ROS_HOSTNAME:-}" ]; then export ROS_HOSTNAME=localhost; fi
devel="${ROS_DEVEL_DIR:-$(pwd)/devel}"
command=("$@")
# setup.bash hands its own arguments to catkin's _setup_util.py: source it with none, or a
# command's --help would be taken as setup's.
set --
if [ -f "$devel/setup.bash" ]; then
  # shellcheck disable=SC1091
  source "$devel/setup.bash"
fi
exec "${command[@]}"
