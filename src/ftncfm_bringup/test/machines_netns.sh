#!/usr/bin/env bash
# machines.launch across two "hosts" on one machine: network namespaces A (10.232.0.1) and B
# (10.232.0.2) joined by a veth pair. B runs an sshd of this test (its own host key and authorized
# key, generated in the test's temp dir; nothing in /etc/ssh or ~/.ssh is read or written) in a
# mount namespace that hides A's data directory. roslaunch runs in A with HOME set to the temp dir
# (its known_hosts holds B's key, its id_ed25519 is the authorized key) and starts the master and
# the coordinator in A, and over SSH two influence workers, distill_node and a distill worker in B.
# Passes when every one of those nodes advertises B's address and its process is in namespace B,
# the coordinator's is in A, a ScoreInfluence goal succeeds and all 36 records were scored by the
# workers in B (which could only fetch the data over ROS).
# Needs root (ip netns, mount) and sshd. Usage: sudo test/machines_netns.sh [DEVEL_DIR] (default: devel)
# In the suite it runs through run_machines_netns.py (time limit, JUnit result, SKIPPED without
# root / netns / sshd). Names carry this shell's PID, so two runs never collide.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../../.." && pwd)
DEVEL=${1:-devel}
[[ $DEVEL = /* ]] || DEVEL="$ROOT/$DEVEL"
export PYENV_VERSION=system OMP_WAIT_POLICY=PASSIVE PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"
unset ROS_HOSTNAME ROS_IP  # ROS_HOSTNAME would win over each namespace's ROS_IP
set +u  # ROS setup scripts read unset variables
# shellcheck disable=SC1091
source "$DEVEL/setup.bash"
set -u
TAG=ftmach$$
NS_A=${TAG}a NS_B=${TAG}b
IP_A=10.232.0.1 IP_B=10.232.0.2
WORK=$(mktemp -d /tmp/ftncfm_machines.XXXXXX)
DIR_A=$WORK/host_a DIR_B=$WORK/host_b SSH_DIR=$WORK/sshd HOME_A=$WORK/home_a
mkdir -p "$DIR_A" "$DIR_B" "$SSH_DIR" "$HOME_A/.ssh"
PIDS=()
SSHD=""

cleanup() {
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do kill -INT "${PIDS[i]}" 2>/dev/null || true; done
  for _ in $(seq 100); do
    alive=0
    for pid in "${PIDS[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [[ $alive = 0 ]] && break
    sleep 0.1
  done
  for pid in "${PIDS[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  # sshd last, once roslaunch has stopped the remote nodes through it (TERM: a background job of
  # a script ignores INT).
  [[ -z $SSHD ]] || kill -TERM "$SSHD" 2>/dev/null || true
  # Whatever the SSH sessions left in B (remote roslaunch, nodes) dies with the namespace's processes.
  for pid in $(ip netns pids "$NS_B" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null || true; done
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
fail() { echo "FAIL: $*"; for f in "$WORK"/*.log; do echo "--- $f"; tail -n 40 "$f"; done; exit 1; }

ip netns add "$NS_A"
ip netns add "$NS_B"
ip link add "${TAG}va" type veth peer name "${TAG}vb"
ip link set "${TAG}va" netns "$NS_A"
ip link set "${TAG}vb" netns "$NS_B"
ip -n "$NS_A" addr add "$IP_A/24" dev "${TAG}va"
ip -n "$NS_B" addr add "$IP_B/24" dev "${TAG}vb"
for ns in "$NS_A" "$NS_B"; do ip -n "$ns" link set lo up; done
ip -n "$NS_A" link set "${TAG}va" up
ip -n "$NS_B" link set "${TAG}vb" up

# Host B's sshd: keys of this test only. StrictModes would refuse keys under the world-writable /tmp.
ssh-keygen -q -t ed25519 -N '' -C "ftncfm test host B" -f "$SSH_DIR/host_key"
ssh-keygen -q -t ed25519 -N '' -C "ftncfm test client" -f "$HOME_A/.ssh/id_ed25519"
cp "$HOME_A/.ssh/id_ed25519.pub" "$SSH_DIR/authorized_keys"
echo "$IP_B $(cut -d' ' -f1,2 "$SSH_DIR/host_key.pub")" > "$HOME_A/.ssh/known_hosts"
cat > "$SSH_DIR/sshd_config" <<EOF
ListenAddress $IP_B
HostKey $SSH_DIR/host_key
AuthorizedKeysFile $SSH_DIR/authorized_keys
PidFile $SSH_DIR/sshd.pid
StrictModes no
UsePAM no
PasswordAuthentication no
KbdInteractiveAuthentication no
PermitRootLogin prohibit-password
AllowUsers $(id -un)
SetEnv ROS_HOME=$DIR_B/ros OMP_WAIT_POLICY=PASSIVE PYENV_VERSION=system
EOF
# B's mount namespace: an empty tmpfs over A's data, and its own /run for sshd's privilege
# separation directory (/run/sshd), so the host's /run is not touched.
ip netns exec "$NS_B" unshare --mount --propagation private sh -c \
  "mount -t tmpfs tmpfs '$DIR_A' && test ! -e '$DIR_A/data' && \
   mount -t tmpfs -o mode=755 tmpfs /run && mkdir -m 755 /run/sshd && \
   exec /usr/sbin/sshd -D -e -f '$SSH_DIR/sshd_config'" > "$WORK/sshd.log" 2>&1 &
SSHD=$!

MASTER=http://$IP_A:11311
# A command prefix, not a function: "${IN_A[@]}" cmd & gives cmd's own PID (ip and env exec it).
IN_A=(ip netns exec "$NS_A" env HOME="$HOME_A" ROS_MASTER_URI=$MASTER ROS_IP=$IP_A ROS_HOME="$DIR_A/ros")
"$DEVEL/lib/ftncfm_influence/make_influence_fixture" "$DIR_A/data" > /dev/null

# roslaunch starts the master (A's address is local), the coordinator here and the rest over SSH.
"${IN_A[@]}" roslaunch ftncfm_bringup machines.launch \
  master_address:=$IP_A worker_address:=$IP_B influence_workers:=2 distill_workers:=1 \
  worker_env_loader:="$ROOT/src/ftncfm_bringup/scripts/env_loader.sh --setup=$DEVEL/setup.bash" \
  influence_overrides:="$ROOT/src/ftncfm_influence/test/influence_coordinator_test.yaml" \
  > "$WORK/roslaunch.log" 2>&1 &
LAUNCH=$!
PIDS+=($LAUNCH)

B_NODES=(/influence_worker_1 /influence_worker_2 /distill_node /distill_worker_1)
for _ in $(seq 300); do
  nodes=$("${IN_A[@]}" rosnode list 2>/dev/null || true)
  ready=1
  for n in /influence_coordinator "${B_NODES[@]}"; do grep -qx "$n" <<< "$nodes" || ready=0; done
  [[ $ready = 1 ]] && break
  kill -0 "$LAUNCH" 2>/dev/null || fail "roslaunch ended before all nodes registered"
  sleep 0.2
done
[[ $ready = 1 ]] || fail "not all nodes registered; rosnode list: $(tr '\n' ' ' <<< "$nodes")"

# Where each node is: the address of its URI at the master, and the network namespace of its PID.
"${IN_A[@]}" /usr/bin/python3 - "$NS_A" "$IP_A" "$NS_B" "$IP_B" "${B_NODES[@]}" <<'PY' || fail "a node runs on the wrong host"
import subprocess, sys
from urllib.parse import urlparse
from xmlrpc.client import ServerProxy
import rosgraph
ns_a, ip_a, ns_b, ip_b, b_nodes = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:]
master = rosgraph.Master("/machines_netns_check")
wrong = []
for node, ns, ip in [("/influence_coordinator", ns_a, ip_a)] + [(n, ns_b, ip_b) for n in b_nodes]:
    uri = master.lookupNode(node)
    pid = ServerProxy(uri).getPid("/machines_netns_check")[2]
    in_ns = subprocess.run(["ip", "netns", "identify", str(pid)], capture_output=True, text=True).stdout.strip()
    print("%-22s %-28s pid %-7d namespace %s" % (node, uri, pid, in_ns))
    if urlparse(uri).hostname != ip or in_ns != ns:
        wrong.append(node)
sys.exit("expected elsewhere: %s" % wrong if wrong else 0)
PY

# The goal through the action's topics (rostopic; no Python actionlib needed).
"${IN_A[@]}" timeout 60 rostopic echo -n 1 /influence_coordinator/score_influence/result \
  > "$WORK/result.txt" 2>&1 &
ECHO=$!
PIDS+=($ECHO)
# The result must not be published before the echo above listens.
listening=0
for _ in $(seq 100); do
  if "${IN_A[@]}" rostopic info /influence_coordinator/score_influence/result 2>/dev/null |
    sed -n '/Subscribers:/,$p' | grep -q '^ \* '; then
    listening=1
    break
  fi
  sleep 0.1
done
[[ $listening = 1 ]] || fail "rostopic echo did not subscribe to the result within 10 s"
"${IN_A[@]}" rostopic pub -1 /influence_coordinator/score_influence/goal \
  ftncfm_msgs/ScoreInfluenceActionGoal "{goal: {dataset_path: '$DIR_A/data/toy.ftncfmds', \
  model_path: '$DIR_A/data/guide.ckpt', depth: 8, minibatch: 8, seed: 11, \
  output_path: '$DIR_A/out/influence.json'}}" > /dev/null
wait "$ECHO" || fail "no result: $(cat "$WORK/result.txt")"
grep -q "success: True" "$WORK/result.txt" || fail "$(cat "$WORK/result.txt")"
/usr/bin/python3 - "$DIR_A/out/influence.json" <<'PY' || fail "records not scored by host B's workers"
import json, sys
records = json.load(open(sys.argv[1]))["records"]
workers = sorted({r["worker_id"] for r in records})
print("records:", len(records), "workers:", workers)
if len(records) != 36 or not set(workers) <= {"influence_worker_1", "influence_worker_2"}:
    sys.exit("expected 36 records, all from influence_worker_1/2 on host B")
PY
echo "PASS: machines.launch ran the coordinator in $NS_A ($IP_A) and the workers and distill_node in $NS_B ($IP_B) over SSH"
