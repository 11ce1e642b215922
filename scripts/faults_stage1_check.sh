#!/usr/bin/env bash
# Faults of stage 1 and ingest that a gtest cannot try as a user would (docs/reliability.md):
# 1. ftncfm_influence killed with SIGKILL while scoring, then the same command again: it resumes
#    from RESULTS.journal and the results equal an uninterrupted run's in every field but the
#    seconds.
# 2. The ROS master killed and started again under ingest_node while it serves an IngestBags goal
#    (the node held with SIGSTOP meanwhile, so the ingest is surely midway): the goal succeeds,
#    its result reaches the client over the connection made before, the cache equals the
#    command's byte for byte; then the node, idle and unknown to the new master, exits with
#    status 75 saying why (IdleMasterWatch), for respawn to start it again.
# Small data made with the project's own tools (2 tasks x 60 recorded episodes, 32 x 32).
# Usage: bash scripts/with-ros.sh bash scripts/faults_stage1_check.sh [WORK_DIR]
# Exit 0 when both hold; about 1 minute on 2 cores. Uses a master of its own on port 11489.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
work="${1:-$(mktemp -d /tmp/faults_stage1.XXXXXX)}"
mkdir -p "$work"
cd "$work"
# shellcheck disable=SC2034  # read by faults_small_data.sh
log_tag=faults_stage1
# shellcheck source=scripts/faults_small_data.sh
source "$root/scripts/faults_small_data.sh"

log "data in $work"
make_small_data 60
status=0

influence=("$bin/ftncfm_influence/ftncfm_influence" --data data.ftds --model guide.ckpt --depth 20
  --repeats 1 --chunk-size 16 --chunks-per-shard 1)
log "ftncfm_influence: uninterrupted"
"${influence[@]}" --out whole.json >whole.log 2>&1
rm -f killed.json killed.json.journal
"${influence[@]}" --out killed.json >killed.log 2>&1 &
kill_after $! killed.log '\[influence\] scoring [1-9]'
log "ftncfm_influence: killed at $(grep -o 'scoring [0-9]*/[0-9]*' killed.log | tail -1)," \
  "$(($(wc -l <killed.json.journal) - 1)) shards journalled, results file $([ -e killed.json ] && echo written || echo absent)"
"${influence[@]}" --out killed.json >rerun.log 2>&1
log "ftncfm_influence: rerun: $(grep resuming rerun.log || echo 'no resume')"
if /usr/bin/python3 - whole.json killed.json <<'PY'; then
import json, sys
def fields(path):
    doc = json.load(open(path))
    doc.pop("seconds")
    for task in doc["tasks"]:
        task.pop("seconds")
    return doc
a, b = fields(sys.argv[1]), fields(sys.argv[2])
sys.exit(0 if a == b else 1)
PY
  log "ftncfm_influence: results identical to the uninterrupted run's (but the seconds)"
else
  log "ftncfm_influence: results DIFFER"
  status=1
fi
[ ! -e killed.json.journal ] || { log "the journal was left behind"; status=1; }

export ROS_MASTER_URI=http://127.0.0.1:11489 ROS_IP=127.0.0.1 ROS_LOG_DIR="$work/ros_log"
unset ROS_HOSTNAME
wait_for() { for _ in $(seq 1 600); do eval "$1" >/dev/null 2>&1 && return 0; sleep 0.1; done; return 1; }
rosmaster --core -p 11489 >master1.log 2>&1 &
master=$!
wait_for "rosparam list"
rosparam load "$root/src/ftncfm_ingest/config/ingest.yaml" /ingest_node
rosparam set /ingest_node/image_width 32
rosparam set /ingest_node/image_height 32
stdbuf -oL -eL "$bin/ftncfm_ingest/ingest_node" _serve_action:=true >node.log 2>&1 &
node=$!
wait_for "rostopic list | grep -q ingest_bags/goal"
rostopic echo /ingest_node/ingest_bags/result >result.log 2>&1 &
echo_pid=$!
wait_for "rostopic info /ingest_node/ingest_bags/result | grep -q rostopic"
bags=$(printf '"%s",' "$work"/demos/*.bag)
bags=${bags%,}
rostopic pub -1 /ingest_node/ingest_bags/goal ftncfm_msgs/IngestBagsActionGoal \
  "{goal: {bag_paths: [$bags], cache_path: $work/node.ftds}}" >/dev/null 2>&1 &
pub_pid=$!
wait_for "grep -q 'ingest: bag' node.log"
kill -STOP $node
log "ingest_node: held at '$(grep -o 'bag [0-9]*/[0-9]*' node.log | tail -1)'; master killed and started again"
kill -KILL $master
wait $master 2>/dev/null || true
rosmaster --core -p 11489 >master2.log 2>&1 &
master=$!
wait_for "rosparam list"
kill -CONT $node
if wait_for "grep -q dataset_id result.log" && grep -q "status: 3" result.log; then
  log "ingest_node: the goal SUCCEEDED; its result reached the client"
else
  log "ingest_node: no SUCCEEDED result"
  status=1
fi
if cmp node.ftds data.ftds; then
  log "ingest_node: cache identical to the command's"
else
  log "ingest_node: cache DIFFERS from the command's"
  status=1
fi
# Then, idle and out of reach (the new master does not know its action), the node exits with
# status 75 naming the master, so that respawn brings it back registered with the new master.
node_rc=0
if wait_for "grep -q 'exits with status 75' node.log"; then
  wait $node || node_rc=$?
  log "ingest_node: exited with status $node_rc after the goal:" \
    "$(grep -o 'the ROS master at [^ ]* was restarted under this node' node.log | tail -1)"
else
  log "ingest_node: still running after the goal, nothing reported"
  kill $node 2>/dev/null || true
  wait $node 2>/dev/null || true
fi
[ "$node_rc" -eq 75 ] || status=1
# rostopic's clean exit would unregister from the master: these two would linger.
kill -KILL $echo_pid $pub_pid 2>/dev/null || true
kill $master
wait $master 2>/dev/null || true
exit $status
