# shellcheck shell=bash
# Sourced by the fault checks (faults_stage3_check.sh, faults_stage1_check.sh): small data made
# with the project's own tools, and a SIGKILL at a point of a job's own progress. The caller sets
# bin (the devel space's lib folder) and log_tag, and runs in its work folder.
# shellcheck disable=SC2154  # bin and log_tag are the caller's

log() { echo "[$log_tag] $*"; }

# Waits until FILE contains a line matching PATTERN (the job's own progress), then SIGKILLs PID.
kill_after() {
  local pid=$1 file=$2 pattern=$3
  until grep -q "$pattern" "$file" 2>/dev/null; do
    kill -0 "$pid" 2>/dev/null || { log "the run ended before '$pattern'"; return 1; }
    sleep 0.05
  done
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null || true
}

# The small model of these checks (32 x 32 images).
small=(--image-size 32 --cnn-channels "8,16" --d-model 16 --heads 2 --layers 1 --feedforward 32
  --action-hidden 16 --batch 8 --threads 1)

# demos/ (2 tasks x EPISODES recorded episodes, seed 3, 32 x 32), data.ftds and a 40-step
# guide.ckpt.
make_small_data() {
  local episodes=$1
  "$bin/ftncfm_sim/ftncfm_record" --dir demos --set demo --tasks reach_yellow_ball,reach_red_cube \
    --episodes "$episodes" --seed 3 --width 32 --height 32 >record.log 2>&1
  "$bin/ftncfm_ingest/ftncfm_ingest" -o data.ftds --image_width 32 --image_height 32 demos/*.bag \
    >ingest.log 2>&1
  "$bin/ftncfm_models/ftncfm_train" --data data.ftds --out guide.ckpt "${small[@]}" \
    --budget-steps 40 >guide.log 2>&1
}
