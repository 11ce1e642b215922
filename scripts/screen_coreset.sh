#!/usr/bin/env bash
# A cheap first look at a coreset candidate for the lab (docs/lab-log.md, entry 12's finding): the
# loss on the source data set's real validation split after STEPS training steps (default 1,000)
# of the recipe of record, per training seed (the best loss up to STEPS, as result.json records
# it). On entry 12's twenty units it ranked seeds like the full training's best validation loss
# (Spearman 0.93), separated FT-NCFM 5 % from random 5 % completely, and tracked random's
# closed-loop success at Spearman -0.92; it found the export bug of lab log entry 14. A screen,
# not a result: whatever it suggests is measured again with scripts/coreset_row.sh and the tests
# of the lab log.
#   bash scripts/with-ros.sh bash scripts/screen_coreset.sh OUT_DIR METHOD RATIO SEED [SEED...]
# Environment: DATASET, GUIDE, WEIGHTS, DISTILL_ARGS, DISTILL_SEED, THREADS as for coreset_row.sh;
#   STEPS (1000). The training is coreset_row.sh's up to STEPS (the recipe's rate is constant
#   before its decay, so the loss at STEPS is the one the full training logs there).
# Writes OUT_DIR/{coreset/, coreset.ftds, screen<S>/{train.log, result.json}} and prints one JSON
# line per seed: {"seed", "steps", "val_loss" (at STEPS), "best_val_loss" (the screen's figure)}.
# Kept outputs are reused.
set -eo pipefail
[ $# -ge 4 ] || { echo "usage: screen_coreset.sh OUT_DIR METHOD RATIO SEED [SEED...]" >&2; exit 2; }
out="$1" method="$2" ratio="$3"
shift 3
root="$(pwd)"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
DATASET="${DATASET:-$root/data/benchmark.ftds}"
STEPS="${STEPS:-1000}"
THREADS="${THREADS:-1}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
source "$root/scripts/pinned_kernels.sh"
# shellcheck source=train_recipe.sh
source "$root/scripts/train_recipe.sh"
MAX_STEPS="$STEPS" recipe_args
# shellcheck source=make_coreset.sh
source "$root/scripts/make_coreset.sh"
log() { echo "[screen_coreset $(date +%H:%M:%S)] $*" >&2; }
mkdir -p "$out"
make_coreset "$out" "$method" "$ratio"
for seed in "$@"; do
  dir="$out/screen$seed"
  mkdir -p "$dir"
  if [ ! -f "$dir/result.json" ]; then
    "$bin/ftncfm_models/ftncfm_train" --data "$out/coreset.ftds" --validation-data "$DATASET" \
      --threads "$THREADS" "${RECIPE_ARGS[@]}" --log-every 100 --seed "$seed" \
      --out "$dir/policy.ckpt" --result "$dir/result.json" >"$dir/train.log" 2>&1 || { tail "$dir/train.log"; exit 1; }
  fi
  /usr/bin/python3 - "$dir" "$seed" <<'PY'
import json, re, sys
directory, seed = sys.argv[1:]
result = json.load(open(f"{directory}/result.json"))
log = open(f"{directory}/train.log").read().replace("\r", "\n")
last = re.findall(r"step (\d+)/\d+ .*?val ([0-9.]+)", log)[-1]
print(json.dumps({"seed": int(seed), "steps": int(last[0]), "val_loss": float(last[1]),
                  "best_val_loss": result["best_val_loss"]}))
PY
done
