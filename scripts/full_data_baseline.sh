#!/usr/bin/env bash
# The full-data baseline study (issue 4): record the benchmark set, ingest it, train the policy on
# all training data for each seed (SPEC convergence rule), train the guide model, evaluate each in
# closed loop, run the controls on the first seed, write docs/results/full_data.json and the table
# in docs/results.md. Every stage is cached or resumable: rerun the same command after an
# interruption and it continues where it stopped (recording and ingest are skipped when done,
# training resumes from its training state, evaluation from its JSONL).
#   bash scripts/with-ros.sh bash scripts/full_data_baseline.sh      (or: make baseline)
# Parameters (environment): SEED_RANGE=reporting|development (scripts/seed_ranges.sh: training
#   seeds and evaluation seed base; SEEDS overrides the training seeds), EPISODES=30
#   CONTROL_EPISODES=10 THREADS=1 PARALLEL=3, the recipe LR BATCH MAX_STEPS EVAL_EVERY PATIENCE
#   LR_DECAYS LR_DECAY_FACTOR LR_DECAY_LATEST_STEP (defaults: scripts/train_recipe.sh) AUGMENT
#   GUIDE_FRACTION (defaults below; together the recipe of record, docs/results.md),
#   EVALUATE_BEFORE_DECAY=0 (1: also evaluate each seed's policy just before its first decay,
#   the same run without the decay), STUDY=<range> (the output folder under
#   data/full_data_baseline, so a lever's run does not reuse another's),
#   EXTRA_TRAIN_ARGS (more ftncfm_train flags for a lever, e.g. "--film-condition ordered"),
#   FTNCFM_DATA=data.
set -eo pipefail
root="$(pwd)"
data="${FTNCFM_DATA:-$root/data}"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
SEED_RANGE="${SEED_RANGE:-reporting}"
# shellcheck source=seed_ranges.sh
source "$root/scripts/seed_ranges.sh"
seed_range "$SEED_RANGE"
out="$data/full_data_baseline/${STUDY:-$SEED_RANGE}"
SEEDS="${SEEDS:-$RANGE_TRAIN_SEEDS}"
SEED_BASE="$RANGE_EVAL_SEED_BASE"
EPISODES="${EPISODES:-30}"
EVALUATE_BEFORE_DECAY="${EVALUATE_BEFORE_DECAY:-0}"
CONTROL_EPISODES="${CONTROL_EPISODES:-10}"
# One torch thread per training and PARALLEL trainings at once: on 2 cores two 1-thread runs
# train more samples per second in total than one 2-thread run (small convs do not scale).
THREADS="${THREADS:-1}"
PARALLEL="${PARALLEL:-3}"
# shellcheck source=train_recipe.sh
source "$root/scripts/train_recipe.sh"
recipe_args
AUGMENT="${AUGMENT:-0}"
GUIDE_FRACTION="${GUIDE_FRACTION:-0.10}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
# Kernels every x86-64 CPU with AVX2 runs, so another machine trains the same weights bit for bit
# (docs/models.md, "Reproducibility"; scripts/reproducibility_check.sh measures it).
source "$root/scripts/pinned_kernels.sh"
# STACK.md: large freed buffers stay mapped (training also tunes malloc in-process).
export GLIBC_TUNABLES="${GLIBC_TUNABLES:-glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=17179869184}"
mkdir -p "$out"
study_start=$(date +%s)
# The commit the study ran from (and whether the tree had uncommitted changes), for the results.
study_commit="$(git -C "$root" rev-parse HEAD 2>/dev/null || echo unknown)"
git -C "$root" diff --quiet HEAD 2>/dev/null || study_commit="$study_commit+dirty"
log() { echo "[baseline $(date +%H:%M:%S)] $*"; }

log "1/6 benchmark demonstrations (cached in $data/benchmark)"
"$bin/ftncfm_sim/ftncfm_record" --set benchmark --dir "$data/benchmark"

cache="$data/benchmark.ftds"
cache_fresh=0
if bash "$root/scripts/dataset_cache_current.sh" "$cache"; then
  cache_fresh=1
  for bag in "$data"/benchmark/*.bag; do [ "$bag" -nt "$cache" ] && cache_fresh=0 && break; done
fi
if [ "$cache_fresh" = 1 ]; then
  log "2/6 ingest: $cache is newer than the bags and of the current format, kept"
else
  log "2/6 ingest -> $cache"
  "$bin/ftncfm_ingest/ftncfm_ingest" -o "$cache" "$data"/benchmark/*.bag
fi

# EXTRA_TRAIN_ARGS is split into flags on purpose.
# shellcheck disable=SC2206
train_args=(--data "$cache" --threads "$THREADS" "${RECIPE_ARGS[@]}"
  ${EXTRA_TRAIN_ARGS:-}
  --augment-shift "$AUGMENT" --checkpoint-every 200 --log-every 100)

# train NAME SEED [extra ftncfm_train args]: skipped when done, resumed from its state otherwise.
train() {
  local dir="$out/$1" seed="$2"
  shift 2
  mkdir -p "$dir"
  if [ -f "$dir/result.json" ] && [ -f "$dir/policy.ckpt" ]; then
    log "  $(basename "$dir"): trained, kept"
    return
  fi
  local resume=()
  [ -f "$dir/state.ckpt" ] && resume=(--resume "$dir/state.ckpt") && log "  resuming $dir"
  "$bin/ftncfm_models/ftncfm_train" "${train_args[@]}" --seed "$seed" --out "$dir/policy.ckpt" \
    --state "$dir/state.ckpt" --result "$dir/result.json" \
    --before-decay-out "$dir/policy_before_decay.ckpt" "${resume[@]}" "$@" \
    >>"$dir/train.log" 2>&1
  tail -n 1 "$dir/train.log"
}

evaluate() {  # evaluate LABEL EPISODES ARGS...
  local label="$1" episodes="$2"
  shift 2
  "$bin/ftncfm_sim/ftncfm_evaluate" --name "$label" --episodes "$episodes" \
    --results-jsonl "$out/episodes.jsonl" --seed-base "$SEED_BASE" --threads 1 "$@"
}

first_seed="${SEEDS%% *}"
log "3/6 policy seeds $SEEDS, $PARALLEL at a time (${RECIPE_ARGS[*]};" \
  "progress in $out/seed*/train.log)"
running=0
for seed in $SEEDS; do
  train "seed$seed" "$seed" &
  running=$((running + 1))
  if [ "$running" -ge "$PARALLEL" ]; then
    wait -n
    running=$((running - 1))
  fi
done
wait
for seed in $SEEDS; do
  [ -f "$out/seed$seed/result.json" ] || { log "training seed $seed failed (see its train.log)"; exit 1; }
done
for seed in $SEEDS; do
  log "4/6 closed-loop evaluation of seed $seed ($EPISODES episodes per task)"
  evaluate "seed$seed" "$EPISODES" --policy "checkpoint:$out/seed$seed/policy.ckpt"
  if [ "$EVALUATE_BEFORE_DECAY" = 1 ] && [ -f "$out/seed$seed/policy_before_decay.ckpt" ]; then
    log "  seed $seed before its learning-rate decay"
    evaluate "seed$seed+before_decay" "$EPISODES" \
      --policy "checkpoint:$out/seed$seed/policy_before_decay.ckpt"
  fi
  if [ "$seed" = "$first_seed" ]; then
    log "5/6 controls on seed $seed ($CONTROL_EPISODES episodes per task)"
    for control in shuffled_instruction blank_image; do
      evaluate "seed$seed+$control" "$CONTROL_EPISODES" --control "$control" \
        --policy "checkpoint:$out/seed$seed/policy.ckpt"
    done
    evaluate "mean_action_trajectory" "$CONTROL_EPISODES" --policy "mean_action_trajectory:$cache"
  fi
done

standard_steps=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps'])" \
  "$out/seed$first_seed/result.json")
log "6/6 guide model: $GUIDE_FRACTION of $standard_steps steps (seed $first_seed), then its evaluation"
train guide "$first_seed" --guide-of "$standard_steps" --guide-fraction "$GUIDE_FRACTION"
evaluate guide "$EPISODES" --policy "checkpoint:$out/guide/policy.ckpt"

# Only the reporting range makes the figures of record; a development run summarizes into its
# own folder (for the lab log in docs/results.md).
if [ "$SEED_RANGE" = reporting ]; then
  summary=(--json "$root/docs/results/full_data.json" --markdown "$root/docs/results.md")
else
  summary=(--json "$out/summary.json")
fi
variants=()
[ "$EVALUATE_BEFORE_DECAY" = 1 ] && variants=(--variants +before_decay)
/usr/bin/python3 "$root/scripts/full_data_results.py" --dir "$out" --seeds $SEEDS \
  --episodes "$EPISODES" --control-episodes "$CONTROL_EPISODES" "${summary[@]}" \
  --seed-range "$SEED_RANGE" --eval-seed-base "$SEED_BASE" --commit "$study_commit" \
  --wall-seconds "$(($(date +%s) - study_start))" "${variants[@]}"
log "done: ${summary[1]} ($(($(date +%s) - study_start)) s of wall time in this invocation)"
