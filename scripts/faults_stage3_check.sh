#!/usr/bin/env bash
# SIGKILL mid-run, then the same command again, for the two long jobs the tables run
# (docs/reliability.md, "Stage 3 (ftncfm_distill) and training (ftncfm_train)"): ftncfm_distill
# with --checkpoint and ftncfm_train with --state (rerun with --resume, as the scripts do). Each
# is killed after a few checkpoints, rerun, and its output compared byte for byte with an
# uninterrupted run. Small data made with the project's own tools (2 tasks x 4 recorded episodes).
# Usage: bash scripts/with-ros.sh bash scripts/faults_stage3_check.sh [WORK_DIR]
# Exit 0 when both outputs are identical; about 1-2 minutes on 2 cores.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
work="${1:-$(mktemp -d /tmp/faults_stage3.XXXXXX)}"
mkdir -p "$work"
cd "$work"
# shellcheck disable=SC2034  # read by faults_small_data.sh
log_tag=faults_stage3
# shellcheck source=scripts/faults_small_data.sh
source "$root/scripts/faults_small_data.sh"

log "data in $work"
make_small_data 4
"$bin/ftncfm_influence/ftncfm_influence" --data data.ftds --model guide.ckpt --out influence.json \
  --depth 20 --repeats 1 >influence.log 2>&1

status=0
distill=("$bin/ftncfm_distill/ftncfm_distill" --dataset data.ftds --guide guide.ckpt
  --weights influence.json --method ftncfm --ratio 0.2 --frequencies 64 --threads 1
  --iterations 3000 --plateau-window 0 --checkpoint-every 50)
log "ftncfm_distill: uninterrupted"
"${distill[@]}" --out distill_ref >distill_ref.log 2>&1
rm -rf distill_run distill.ckpt
"${distill[@]}" --out distill_run --checkpoint distill.ckpt >distill_killed.log 2>&1 &
kill_after $! distill_killed.log "^iteration 2[0-9][0-9]/"
log "ftncfm_distill: killed at $(grep '^iteration' distill_killed.log | tail -1 | cut -d' ' -f2)" \
  "($(find distill_run -type f 2>/dev/null | wc -l) files in its output folder), the same command again"
"${distill[@]}" --out distill_run --checkpoint distill.ckpt >distill_rerun.log 2>&1
if cmp distill_run/coreset.bag distill_ref/coreset.bag; then
  log "ftncfm_distill: coreset.bag identical to the uninterrupted run's"
else
  log "ftncfm_distill: coreset.bag DIFFERS"
  status=1
fi

train=("$bin/ftncfm_models/ftncfm_train" --data data.ftds "${small[@]}" --budget-steps 3000
  --eval-every 100 --checkpoint-every 100 --log-every 100)
log "ftncfm_train: uninterrupted"
"${train[@]}" --out train_ref.ckpt >train_ref.log 2>&1
rm -f train_run.ckpt train.state
"${train[@]}" --out train_run.ckpt --state train.state >train_killed.log 2>&1 &
kill_after $! train_killed.log "step 500/"
log "ftncfm_train: killed after step $(grep -o 'step [0-9]*' train_killed.log | tail -1 | cut -d' ' -f2)," \
  "rerun with --resume"
"${train[@]}" --out train_run.ckpt --state train.state --resume train.state >train_rerun.log 2>&1
if cmp train_run.ckpt train_ref.ckpt; then
  log "ftncfm_train: policy checkpoint identical to the uninterrupted run's"
else
  log "ftncfm_train: policy checkpoint DIFFERS"
  status=1
fi
exit $status
