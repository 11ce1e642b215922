#!/usr/bin/env bash
# `make demo`: the whole FT-NCFM pipeline over ROS on the embedded default data
# (roslaunch ftncfm_bringup distill.launch, docs/pipeline.md), then the final table.
# A rerun skips every stage whose output is complete and current.
# Environment: FTNCFM_DATA (default ./data), DEMO_RATIO (default: pipeline_demo.yaml's), DEMO_WORKERS (default 2),
# DEMO_ROS_PORT (default 11399: a master of its own, started by roslaunch).
set -eo pipefail
root="$(pwd)"
data="${FTNCFM_DATA:-$root/data}"
out="$data/demo_pipeline"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
export ROSCONSOLE_STDOUT_LINE_BUFFERED=1  # stage progress reaches a piped or logged terminal at once
export ROS_MASTER_URI="http://localhost:${DEMO_ROS_PORT:-11399}"
export ROS_HOME="${ROS_HOME:-$data/ros_home}"
mkdir -p "$out" "$ROS_HOME"

echo "[demo] record -> ingest -> guide -> influence (coordinator + workers) -> counterexamples ->"
echo "[demo] distillation -> coreset bag -> coreset / random-subset / full-data policies -> closed loop"
start=$(date +%s)
roslaunch ftncfm_bringup distill.launch output_dir:="$out" \
  ratio:="${DEMO_RATIO:-}" workers:="${DEMO_WORKERS:-2}" exit_when_done:=true \
  overrides:="$root/src/ftncfm_bringup/config/pipeline_demo.yaml"
echo "[demo] pipeline ended after $(( $(date +%s) - start )) s; the table ($out/results.md):"
cat "$out/results.md"
