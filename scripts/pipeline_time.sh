#!/usr/bin/env bash
# `make pipeline-time`: issue 16's end-to-end budget, measured. Records the benchmark set (not a
# budget stage: the user's bags exist already), runs `roslaunch ftncfm_bringup distill.launch` on
# it with config/pipeline_time.yaml (the 5 % coreset, then the full-data policy, every stage the way
# distill.launch runs it, one torch thread per node, K = 2 influence workers), samples the load
# average every 10 s and every node's resident memory every 2 s, and writes
# docs/results/pipeline_time.json and docs/results/pipeline_time.md (scripts/pipeline_time.py).
# Run it with nothing else on the machine: the full-data training is the denominator and must be
# timed alone. A rerun into the same OUT skips the current stages and keeps their recorded
# seconds; start from an empty OUT for a new measurement. `make scaling` (scripts/scaling.sh) runs
# it at 1x, 2x and 4x the benchmark's episodes.
# Environment: OUT (default data/pipeline_time), PIPELINE_TIME_PORT (default 11398),
# JSON / TABLE (default docs/results/pipeline_time.{json,md}), EPISODES (per task, default the
# benchmark set's 200: more are new seeds), FULL_DATA (default true; false: no full-data training,
# no ratio).
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
out="$(realpath -m "${OUT:-data/pipeline_time}")"
json="${JSON:-$root/docs/results/pipeline_time.json}"
table="${TABLE:-$root/docs/results/pipeline_time.md}"
full_data="${FULL_DATA:-true}"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
export ROSCONSOLE_STDOUT_LINE_BUFFERED=1
export ROS_MASTER_URI="http://localhost:${PIPELINE_TIME_PORT:-11398}"
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"  # the master and the nodes bind to loopback
export ROS_HOME="${ROS_HOME:-$out/ros_home}"
mkdir -p "$out" "$ROS_HOME"
log() { echo "[pipeline-time] $(date +%H:%M:%S) $*"; }
commit="$(git -C "$root" rev-parse HEAD 2>/dev/null || echo unknown)"
git -C "$root" diff --quiet HEAD 2>/dev/null || commit="$commit+dirty"

log "benchmark demonstrations -> $out/benchmark"
episodes=()
[ -n "${EPISODES:-}" ] && episodes=(--episodes "$EPISODES")
"$bin/ftncfm_sim/ftncfm_record" --set benchmark "${episodes[@]}" --dir "$out/benchmark"

# Every ROS node's resident memory (its __name and VmRSS) every 2 s, the load every 10 s; one
# grep finds the nodes, so the sampler costs a few processes per sample, not one per process.
sample_rss() {
  local t f p cmd name rss
  t="$(date +%s.%N)"
  for f in $(grep -l -a "__name:=" /proc/[0-9]*/cmdline 2>/dev/null); do
    p="${f%/cmdline}"
    cmd="$(tr '\0' ' ' <"$f" 2>/dev/null)" || continue
    name="${cmd##*__name:=}"
    rss="$(awk '/^VmRSS/ {print $2}' "$p/status" 2>/dev/null)"
    if [ -n "$rss" ]; then echo "$t ${name%% *} $rss"; fi
  done
  return 0  # a node that exits between the grep and the read is skipped, not fatal (set -e)
}
( set +e
  i=0; while true; do
    sample_rss >>"$out/rss.txt"
    if [ $((i % 5)) = 0 ]; then echo "$(date +%s.%N) $(cut -d' ' -f1 /proc/loadavg)" >>"$out/load.txt"; fi
    i=$((i + 1)); sleep 2
  done ) &
sampler=$!
trap 'kill $sampler 2>/dev/null || true' EXIT

overrides="$root/src/ftncfm_bringup/config/pipeline_time.yaml"
if [ "$full_data" != true ]; then
  overrides="$out/overrides.yaml"
  sed 's/^full_data: true /full_data: false/' "$root/src/ftncfm_bringup/config/pipeline_time.yaml" \
    >"$overrides"
  grep -q '^full_data: false' "$overrides" || { echo "no full_data line in pipeline_time.yaml" >&2; exit 1; }
fi
command="roslaunch ftncfm_bringup distill.launch bags:=[$out/benchmark] output_dir:=$out/pipeline overrides:=$overrides"
log "$command"
roslaunch ftncfm_bringup distill.launch bags:="[$out/benchmark]" output_dir:="$out/pipeline" \
  exit_when_done:=true overrides:="$overrides"
kill "$sampler" 2>/dev/null || true

/usr/bin/python3 "$root/scripts/pipeline_time.py" "$out/pipeline" --load "$out/load.txt" \
  --rss "$out/rss.txt" --json "$json" --table "$table" --commit "$commit" \
  --command "$([ -n "${EPISODES:-}" ] && echo "EPISODES=$EPISODES ")FULL_DATA=$full_data make pipeline-time ($command)"
log "wrote $json and $table"
