#!/usr/bin/env bash
# One row of the coreset tables for one training seed: make the coreset (ftncfm_distill, any
# --method), ingest its bag, train a policy on it with the full-data recipe (validating on the
# source data set's validation split), evaluate it in closed loop. Every step is skipped when its
# output exists and resumed where it can (training from its state, evaluation from its JSONL), so
# the same command continues after an interruption.
#   bash scripts/with-ros.sh bash scripts/coreset_row.sh OUT_DIR METHOD RATIO TRAIN_SEED
# Environment: DATASET (default data/benchmark.ftds), GUIDE (the guide checkpoint, NCFM methods),
#   WEIGHTS (stage-1 results, ftncfm / random_weights / topk), SEED_RANGE (development; the
#   evaluation seeds), EPISODES (20), DISTILL_SEED (42), DISTILL_ARGS (more ftncfm_distill flags),
#   EXTRA_TRAIN_ARGS (more ftncfm_train flags), THREADS (1). The recipe is the baseline's
#   (scripts/train_recipe.sh; LR BATCH MAX_STEPS EVAL_EVERY PATIENCE LR_DECAYS
#   LR_DECAY_FACTOR LR_DECAY_LATEST_STEP override it), KEEP_UNITS_INTO (a folder in git, e.g.
#   docs/results/lab/units: OUT_DIR's finished units are saved there with scripts/tables_rows.py,
#   so a study of many hours survives a new machine; unset: not kept).
#   Writes OUT_DIR/{coreset/, coreset.ftds, seed<S>/{policy.ckpt, result.json, episodes.jsonl,
#   evaluation.json}, row.json}.
# Several seeds of one row may run at once (scripts/tables.sh does): the coreset is made once
# under a lock, each seed evaluates into its own JSONL, row.json is updated under the lock.
set -eo pipefail
[ $# -eq 4 ] || { echo "usage: coreset_row.sh OUT_DIR METHOD RATIO TRAIN_SEED" >&2; exit 2; }
out="$1" method="$2" ratio="$3" seed="$4"
root="$(pwd)"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
DATASET="${DATASET:-$root/data/benchmark.ftds}"
SEED_RANGE="${SEED_RANGE:-development}"
# shellcheck source=seed_ranges.sh
source "$root/scripts/seed_ranges.sh"
seed_range "$SEED_RANGE"
EPISODES="${EPISODES:-20}"
THREADS="${THREADS:-1}"
DISTILL_SEED="${DISTILL_SEED:-42}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
source "$root/scripts/pinned_kernels.sh"
# shellcheck source=train_recipe.sh
source "$root/scripts/train_recipe.sh"
# shellcheck source=make_coreset.sh
source "$root/scripts/make_coreset.sh"
log() { echo "[coreset_row $(date +%H:%M:%S)] $*"; }
mkdir -p "$out"
exec 9>"$out/.row.lock"

# 1-2. The coreset and its ingest, made once under the lock.
flock 9
make_coreset "$out" "$method" "$ratio"
flock -u 9

# 3. The policy, with the full-data recipe, on every coreset sample.
dir="$out/seed$seed"
mkdir -p "$dir"
recipe_args
# shellcheck disable=SC2206
train_args=(--data "$out/coreset.ftds" --validation-data "$DATASET" --threads "$THREADS"
  "${RECIPE_ARGS[@]}" ${EXTRA_TRAIN_ARGS:-} --checkpoint-every 200 --log-every 100 --seed "$seed"
  --out "$dir/policy.ckpt" --state "$dir/state.ckpt" --result "$dir/result.json")
if [ -f "$dir/evaluation.json" ] && [ ! -f "$dir/result.json" ]; then
  # Restored from kept units (scripts/tables_rows.py restore): its policy is not kept, and a new
  # training would be scored by the old episodes the evaluator resumes from.
  log "seed $seed was restored from kept units: read, not rerun (remove $dir to run it again)"
  exit 0
fi
if [ -f "$dir/result.json" ] && [ -f "$dir/policy.ckpt" ]; then
  log "3/4 training seed $seed: kept"
else
  [ -f "$dir/state.ckpt" ] && train_args+=(--resume "$dir/state.ckpt")
  log "3/4 training seed $seed (progress in $dir/train.log)"
  "$bin/ftncfm_models/ftncfm_train" "${train_args[@]}" >>"$dir/train.log" 2>&1 ||
    { tail "$dir/train.log"; exit 1; }
fi

# 4. Closed-loop evaluation on the range's evaluation seeds (resumes from the JSONL).
log "4/4 evaluation of seed $seed ($EPISODES episodes per task, $SEED_RANGE range)"
"$bin/ftncfm_sim/ftncfm_evaluate" --name "seed$seed" --episodes "$EPISODES" \
  --results-jsonl "$dir/episodes.jsonl" --seed-base "$RANGE_EVAL_SEED_BASE" --threads 1 \
  --policy "checkpoint:$dir/policy.ckpt" --report-json "$dir/evaluation.json" >>"$dir/evaluate.log" 2>&1 ||
  { tail "$dir/evaluate.log"; exit 1; }
flock 9
/usr/bin/python3 - "$out" "$method" "$ratio" "$seed" "$SEED_RANGE" "$EPISODES" <<'PY'
import json, os, sys
out, method, ratio, seed, seed_range, episodes = sys.argv[1:]
manifest = json.load(open(f"{out}/coreset/manifest.json"))
result = json.load(open(f"{out}/seed{seed}/result.json"))
report = json.load(open(f"{out}/seed{seed}/evaluation.json"))
try:
    distill_seconds = float(open(f"{out}/distill_seconds.txt").read())
except (OSError, ValueError):
    distill_seconds = None
row_path = f"{out}/row.json"
try:
    row = json.load(open(row_path))
except (OSError, ValueError):
    row = {"method": method, "ratio": float(ratio), "seeds": {}}
row.update({"samples": manifest.get("sample_count"), "dataset_id": manifest.get("dataset", {}).get("id"),
            "distill_status": manifest.get("status"), "distill_iterations": manifest.get("iterations"),
            "distill_seconds": distill_seconds, "seed_range": seed_range,
            "episodes_per_task": int(episodes)})
row["seeds"][seed] = {"report": report, "train_steps": result.get("steps"),
                      "train_seconds": result.get("seconds"), "stop_reason": result.get("stop_reason"),
                      "episodes_jsonl": f"seed{seed}/episodes.jsonl"}
with open(row_path + ".tmp", "w") as f:
    json.dump(row, f, indent=1, sort_keys=True)
os.replace(row_path + ".tmp", row_path)
print(json.dumps({"row": row_path, "seed": seed, "train_steps": result.get("steps")}))
PY
if [ -n "${KEEP_UNITS_INTO:-}" ]; then
  /usr/bin/python3 "$root/scripts/tables_rows.py" save --tables-dir "$(dirname "$out")" \
    --row "$(basename "$out")" --into "$KEEP_UNITS_INTO"
fi
log "done: $out/row.json"
