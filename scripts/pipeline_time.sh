#!/usr/bin/env bash
# `make pipeline-time`: issue 16's end-to-end budget, measured. Records the benchmark set (not a
# budget stage: the user's bags exist already), runs `roslaunch ftncfm_bringup distill.launch` on
# it with config/pipeline_time.yaml (the 5 % coreset, then the full-data policy, every stage the way
# distill.launch runs it, one torch thread per node, K = 2 influence workers), samples the load
# average every 10 s, and writes docs/results/pipeline_time.json and docs/results/pipeline_time.md
# (scripts/pipeline_time.py). Run it with nothing else on the machine: the full-data training is
# the denominator and must be timed alone. A rerun into the same OUT skips the current stages and
# keeps their recorded seconds; start from an empty OUT for a new measurement.
# Environment: OUT (default data/pipeline_time), PIPELINE_TIME_PORT (default 11398),
# JSON / TABLE (default docs/results/pipeline_time.{json,md}).
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
out="$(realpath -m "${OUT:-data/pipeline_time}")"
json="${JSON:-$root/docs/results/pipeline_time.json}"
table="${TABLE:-$root/docs/results/pipeline_time.md}"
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
"$bin/ftncfm_sim/ftncfm_record" --set benchmark --dir "$out/benchmark"

( while true; do echo "$(date +%s.%N) $(cut -d' ' -f1 /proc/loadavg)"; sleep 10; done ) \
  >>"$out/load.txt" &
sampler=$!
trap 'kill $sampler 2>/dev/null || true' EXIT

command="roslaunch ftncfm_bringup distill.launch bags:=[$out/benchmark] output_dir:=$out/pipeline overrides:=src/ftncfm_bringup/config/pipeline_time.yaml"
log "$command"
roslaunch ftncfm_bringup distill.launch bags:="[$out/benchmark]" output_dir:="$out/pipeline" \
  exit_when_done:=true overrides:="$root/src/ftncfm_bringup/config/pipeline_time.yaml"
kill "$sampler" 2>/dev/null || true

/usr/bin/python3 "$root/scripts/pipeline_time.py" "$out/pipeline" --load "$out/load.txt" \
  --json "$json" --table "$table" --command "make pipeline-time ($command)" --commit "$commit"
log "wrote $json and $table"
