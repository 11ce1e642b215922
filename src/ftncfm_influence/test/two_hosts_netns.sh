#!/usr/bin/env bash
# Two "hosts" on one machine: network namespaces A and B joined by a veth pair (10.231.0.1/.2).
# A runs the master and influence_coordinator with the data in DIR_A; B runs one influence_worker
# whose mount namespace hides DIR_A (an empty tmpfs over it), so it can only get the data set and
# the checkpoint over ROS (FetchBlob). Passes when the goal succeeds, every record was scored by
# B's worker and B's cache holds byte-identical copies of both files.
# Needs root (ip netns, mount). Usage: sudo test/two_hosts_netns.sh [DEVEL_DIR]   (default: devel)
# In the suite it runs through run_two_hosts_netns.py (time limit, JUnit result, SKIPPED without root).
# Namespaces and the veth pair are named after this shell's PID, so two runs never collide, and the
# master listens inside namespace A, so a busy port 11311 on the host's loopback does not matter.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../../.." && pwd)
DEVEL=${1:-devel}
[[ $DEVEL = /* ]] || DEVEL="$ROOT/$DEVEL"
export PYENV_VERSION=system OMP_WAIT_POLICY=PASSIVE
# A node advertises ROS_HOSTNAME before ROS_IP: a host-wide "localhost" would send B's worker to itself.
unset ROS_HOSTNAME
set +u  # ROS setup scripts read unset variables
# shellcheck disable=SC1091
source "$DEVEL/setup.bash"
set -u
BIN="$DEVEL/lib/ftncfm_influence"
TAG=ftncfm$$
NS_A=${TAG}a NS_B=${TAG}b
IP_A=10.231.0.1 IP_B=10.231.0.2
WORK=$(mktemp -d /tmp/ftncfm_two_hosts.XXXXXX)
DIR_A=$WORK/host_a DIR_B=$WORK/host_b
mkdir -p "$DIR_A" "$DIR_B"
PIDS=()

cleanup() {
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do kill -INT "${PIDS[i]}" 2>/dev/null || true; done
  for _ in $(seq 50); do
    alive=0
    for pid in "${PIDS[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [[ $alive = 0 ]] && break
    sleep 0.1
  done
  for pid in "${PIDS[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  ip netns del "$NS_A" 2>/dev/null || true
  ip netns del "$NS_B" 2>/dev/null || true
  ip link del "${TAG}va" 2>/dev/null || true  # still in the root namespace if we died early
  [[ ${KEEP:-0} = 1 ]] || rm -rf "$WORK"
}
trap cleanup EXIT
# Without these, a TERM or INT ends bash without running the EXIT trap (namespaces would stay).
trap 'exit 143' TERM
trap 'exit 130' INT
trap 'exit 129' HUP

ip netns add "$NS_A"
ip netns add "$NS_B"
ip link add "${TAG}va" type veth peer name "${TAG}vb"
ip link set "${TAG}va" netns "$NS_A"
ip link set "${TAG}vb" netns "$NS_B"
ip -n "$NS_A" addr add "$IP_A/24" dev "${TAG}va"
ip -n "$NS_B" addr add "$IP_B/24" dev "${TAG}vb"
for ns in "$NS_A" "$NS_B"; do
  ip -n "$ns" link set lo up
done
ip -n "$NS_A" link set "${TAG}va" up
ip -n "$NS_B" link set "${TAG}vb" up

MASTER=http://$IP_A:11311
# A command prefix, not a function: "${IN_A[@]}" cmd & gives cmd's own PID (ip and env exec it).
IN_A=(ip netns exec "$NS_A" env ROS_MASTER_URI=$MASTER ROS_IP=$IP_A ROS_HOME="$DIR_A/ros")

# Polls the command until it succeeds; the check fails naming WHAT after TRIES polls SEC apart
# (a loop that fell through went on as if the condition held).
wait_until() {
  local what=$1 tries=$2 interval=$3
  shift 3
  for _ in $(seq "$tries"); do "$@" && return 0; sleep "$interval"; done
  echo "FAIL: $what (not within $tries polls of $interval s)"
  exit 1
}
master_up() { "${IN_A[@]}" rosparam list > /dev/null 2>&1; }
coordinator_up() {
  "${IN_A[@]}" rosservice list 2>/dev/null | grep -q /influence_coordinator/request_shard
}
result_has_a_subscriber() {
  "${IN_A[@]}" rostopic info /influence_coordinator/score_influence/result 2>/dev/null |
    sed -n '/Subscribers:/,$p' | grep -q '^ \* '
}

"$BIN/make_influence_fixture" "$DIR_A/data" > /dev/null
"${IN_A[@]}" roscore -p 11311 > "$WORK/roscore.log" 2>&1 &
PIDS+=($!)
wait_until "the master on host A answers" 50 0.2 master_up
"${IN_A[@]}" rosparam load "$ROOT/src/ftncfm_influence/config/influence_coordinator.yaml" /influence_coordinator
"${IN_A[@]}" rosparam load "$ROOT/src/ftncfm_influence/test/influence_coordinator_test.yaml" /influence_coordinator
"${IN_A[@]}" "$BIN/influence_coordinator" > "$WORK/coordinator.log" 2>&1 &
PIDS+=($!)

# Host B: its own network namespace, and DIR_A hidden under an empty tmpfs.
ip netns exec "$NS_B" unshare --mount --propagation private sh -c \
  "mount -t tmpfs tmpfs '$DIR_A' && test ! -e '$DIR_A/data' && \
   exec env ROS_MASTER_URI=$MASTER ROS_IP=$IP_B ROS_HOME='$DIR_B/ros' '$BIN/influence_worker' \
   __name:=host_b_worker _work_dir:='$DIR_B/cache' _blob_piece_bytes:=16384" \
  > "$WORK/worker.log" 2>&1 &
PIDS+=($!)

# The goal through the action's topics (rostopic; no Python actionlib needed).
"${IN_A[@]}" timeout 60 rostopic echo -n 1 /influence_coordinator/score_influence/result \
  > "$WORK/result.txt" 2>&1 &
ECHO=$!
PIDS+=($ECHO)
wait_until "the coordinator serves request_shard" 100 0.2 coordinator_up
# The result must not be published before the echo above listens: wait until the master lists it
# among the result topic's subscribers.
wait_until "rostopic echo subscribes to the result" 100 0.1 result_has_a_subscriber
"${IN_A[@]}" rostopic pub -1 /influence_coordinator/score_influence/goal \
  ftncfm_msgs/ScoreInfluenceActionGoal "{goal: {dataset_path: '$DIR_A/data/toy.ftncfmds', \
  model_path: '$DIR_A/data/guide.ckpt', depth: 8, minibatch: 8, seed: 11, \
  output_path: '$DIR_A/out/influence.json'}}" > /dev/null
wait "$ECHO" || { echo "FAIL: no result"; cat "$WORK/result.txt"; exit 1; }
grep -q "success: True" "$WORK/result.txt" || { echo "FAIL:"; cat "$WORK/result.txt"; exit 1; }
/usr/bin/python3 - "$DIR_A/out/influence.json" <<'PY'
import json, sys
records = json.load(open(sys.argv[1]))["records"]
workers = sorted({r["worker_id"] for r in records})
print("records:", len(records), "workers:", workers)
if workers != ["host_b_worker"] or len(records) != 36:
    sys.exit("FAIL: expected 36 records, all from host_b_worker")
PY

blobs=("$DIR_B"/cache/*.blob)
[[ ${#blobs[@]} -eq 2 ]] || { echo "FAIL: host B cache holds ${#blobs[@]} blobs"; exit 1; }
for f in "$DIR_A/data/toy.ftncfmds" "$DIR_A/data/guide.ckpt"; do
  found=0
  for b in "${blobs[@]}"; do cmp -s "$f" "$b" && found=1; done
  [[ $found = 1 ]] || { echo "FAIL: no byte-identical copy of $f on host B"; exit 1; }
done
echo "PASS: worker in namespace $NS_B ($IP_B) fetched both files over ROS and scored every sample"
