#!/usr/bin/env bash
# roslaunch <machine env-loader="...">: sets up the ROS environment on a remote host, then runs the
# command roslaunch appends (its child `roslaunch -c ...`). roslaunch runs it over SSH as
#   env ROS_MASTER_URI=<master> env_loader.sh [OPTIONS] roslaunch -c NAME -u URI ...
# so OPTIONS are written into the machine's env-loader attribute (machines.launch does).
# Options:
#   --setup=FILE     the workspace's setup.bash; default: the devel space of the source tree this
#                    script lies in (<ws>/devel/setup.bash), else the install space it was installed
#                    into (<prefix>/setup.bash)
#   --ros-ip=ADDR    the address this host's nodes advertise; empty or absent: the source address of
#                    this host's route to the master (from ROS_MASTER_URI)
#   --ros-hostname=NAME  advertise a name instead (ROS_HOSTNAME; only where every host resolves it)
# docs/machines.md explains the setup of a real host.
set -eo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
setup="" ros_ip="" ros_hostname=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --setup=*) setup=${1#*=} ;;
    --ros-ip=*) ros_ip=${1#*=} ;;
    --ros-hostname=*) ros_hostname=${1#*=} ;;
    --) shift; break ;;
    -*) echo "env_loader.sh: unknown option '$1'" >&2; exit 2 ;;
    *) break ;;
  esac
  shift
done
[[ $# -gt 0 ]] || { echo "env_loader.sh: no command to run (usage: env_loader.sh [OPTIONS] COMMAND...)" >&2; exit 2; }

if [[ -z $setup ]]; then
  for candidate in "$here/../../../devel/setup.bash" "$here/../../../setup.bash"; do
    [[ -f $candidate ]] && { setup=$candidate; break; }
  done
  [[ -n $setup ]] || { echo "env_loader.sh: no devel/setup.bash or setup.bash above $here; pass --setup=FILE" >&2; exit 1; }
fi
[[ -f $setup ]] || { echo "env_loader.sh: setup file '$setup' does not exist" >&2; exit 1; }
# shellcheck disable=SC1090
source "$setup"

# The master's host as this host's route to it sees it: its source address is the one the master
# and the other hosts can reach this host at.
route_source_to_master() {
  local host=${ROS_MASTER_URI#*://}
  host=${host%%/*}
  host=${host%:*}
  local ip
  ip=$(getent ahostsv4 "$host" | awk 'NR == 1 {print $1}')
  [[ -n $ip ]] || { echo "env_loader.sh: cannot resolve the master host '$host' of ROS_MASTER_URI=$ROS_MASTER_URI" >&2; return 1; }
  ip route get "$ip" | awk '{for (i = 1; i < NF; i++) if ($i == "src") {print $(i + 1); exit}}'
}

if [[ -n $ros_hostname ]]; then
  export ROS_HOSTNAME=$ros_hostname
  unset ROS_IP
else
  if [[ -z $ros_ip ]]; then
    [[ -n ${ROS_MASTER_URI:-} ]] || { echo "env_loader.sh: ROS_MASTER_URI is not set and no --ros-ip given" >&2; exit 1; }
    ros_ip=$(route_source_to_master)
    [[ -n $ros_ip ]] || { echo "env_loader.sh: no route from this host to the master of $ROS_MASTER_URI; pass --ros-ip=ADDR" >&2; exit 1; }
  fi
  export ROS_IP=$ros_ip
  unset ROS_HOSTNAME  # it would win over ROS_IP
fi
exec "$@"
