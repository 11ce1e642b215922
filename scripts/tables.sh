#!/usr/bin/env bash
# The paper's tables on our benchmark (issue 14): every coreset row of docs/results/tables.json,
# made, trained and evaluated the way scripts/coreset_row.sh does one, then summarized by
# scripts/tables_report.py into the JSON, the tables in docs/results.md and the plots in
# docs/images/. Resumable at every level: inputs, stage 2, each row's coreset, each seed's
# training and evaluation are kept when done and resumed when interrupted, so rerunning the same
# command continues; background-friendly (`nohup make tables > tables.log &`); progress goes to
# stdout and DATA/tables/<row>/seed<S>/train.log.
#   bash scripts/with-ros.sh bash scripts/tables.sh          (or: make tables)
# Environment:
#   PHASE    1 (default: full data from docs/results/full_data.json, random_5, topk_5, ftncfm_5,
#            no_contrast_5), 2 (ftncfm_1/_10, random_1/_10, random_weights_5, uniform_ncfm_5, the
#            beta sweep) or all
#   ROWS     only these rows (space-separated names), in this order
#   SEEDS    training seeds of the reporting rows (default: the reporting range's 101 202 303)
#   LANES    rows x seeds trained at once (default 2: one 1-thread training per core)
#   EPISODES evaluation episodes per task (default 30; DEV_EPISODES, default 20, for the
#            development-range beta sweep, as every development study); FTNCFM_DATA (default data)
#   REPORT_ONLY=1 only rewrite the JSON, tables and plots from what exists; REPORT=0 never
#            touch them (a rerun check or a lab study into another OUT)
#   OUT      where the rows go (default DATA/tables)
#   SEED_RANGE  reporting (default) or development: the training and evaluation seeds of every
#            row but the beta sweep (the lab's studies run on development; EPISODES then defaults
#            to DEV_EPISODES)
#   PHASE_BINS  episode phases of the phase_ftncfm rows (default 5; scripts/phase_balance.py)
#   NCFM_ARGS   more ftncfm_distill flags for every NCFM-path row (ftncfm, no_contrast,
#            random_weights, uniform_ncfm, phase, beta), e.g. "--synthesize-actions false"; a row's
#            coreset is made once: delete its folder when these change
#   PIPELINE_INPUTS  a distill.launch output folder (make pipeline-time's data/pipeline_time/
#            pipeline): its data set, guide, stage 1 (influence.json) and stage 2 (refined.json)
#            are every row's inputs and its stages/*.json their seconds, so the rows measure what
#            distill.launch makes; unset, the tables make their own (below)
# The guide, stage 1 and stage 2 are the pipeline's defaults (seed 42, 10 % of the development
# recipe's 16,000 steps), the inputs of scripts/contrast_validation.sh, made here when missing.
set -eo pipefail
root="$(pwd)"
data="${FTNCFM_DATA:-$root/data}"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
PHASE="${PHASE:-1}"
LANES="${LANES:-2}"
DEV_EPISODES="${DEV_EPISODES:-20}"
SEED_RANGE="${SEED_RANGE:-reporting}"
if [ "$SEED_RANGE" = development ]; then EPISODES="${EPISODES:-$DEV_EPISODES}"; fi
EPISODES="${EPISODES:-30}"
PHASE_BINS="${PHASE_BINS:-5}"
INPUT_THREADS="${INPUT_THREADS:-2}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
source "$root/scripts/pinned_kernels.sh"
export GLIBC_TUNABLES="${GLIBC_TUNABLES:-glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=17179869184}"
# shellcheck source=seed_ranges.sh
source "$root/scripts/seed_ranges.sh"
seed_range "$SEED_RANGE"
SEEDS="${SEEDS:-$RANGE_TRAIN_SEEDS}"
# shellcheck source=pipeline_inputs.sh
source "$root/scripts/pipeline_inputs.sh"
log() { echo "[tables $(date +%H:%M:%S)] $*"; }
out="${OUT:-$data/tables}"
mkdir -p "$out"
commit="$(git -C "$root" rev-parse HEAD 2>/dev/null || echo unknown)"
git -C "$root" diff --quiet HEAD 2>/dev/null || commit="$commit+dirty"

phase1_rows="ftncfm_5 random_5 topk_5 no_contrast_5"
beta_rows="beta_0.1_5 beta_0.5_5 beta_1.0_5 beta_1.5_5 beta_2.0_5"
phase2_rows="ftncfm_1 random_1 ftncfm_10 random_10 random_weights_5 uniform_ncfm_5 $beta_rows"
case "$PHASE" in
  1) rows="$phase1_rows" ;;
  2) rows="$phase2_rows" ;;
  all) rows="$phase1_rows $phase2_rows" ;;
  *) echo "PHASE must be 1, 2 or all (got '$PHASE')" >&2; exit 2 ;;
esac
rows="${ROWS:-$rows}"

# The finished units of the tables of record are kept in git (data/ is not): restored before the
# units run, so a fresh checkout resumes what an earlier machine finished; saved after them.
kept="$root/docs/results/tables_rows"
keep_units() {
  [ "$out" = "$data/tables" ] || return 0
  /usr/bin/python3 "$root/scripts/tables_rows.py" "$1" --tables-dir "$out" \
    $([ "$1" = save ] && echo --into || echo --from) "$kept"
}

# The rows' inputs: a distill.launch run's, or the tables' own (made below by pipeline_inputs).
if [ -n "${PIPELINE_INPUTS:-}" ]; then
  inputs_dir="$PIPELINE_INPUTS"
  CACHE="$inputs_dir/dataset.ftds" GUIDE="$inputs_dir/guide.ckpt"
  INFLUENCE="$inputs_dir/influence.json" refined="$inputs_dir/refined.json"
  for f in "$CACHE" "$GUIDE" "$INFLUENCE" "$refined" "$inputs_dir/stages/counterexamples.json"; do
    [ -f "$f" ] || { echo "tables: PIPELINE_INPUTS=$inputs_dir has no $f (make pipeline-time makes it)" >&2; exit 2; }
  done
  report_inputs=(--guide-dir "$inputs_dir" --influence "$INFLUENCE" --stage2-dir "$inputs_dir"
    --stages-dir "$inputs_dir/stages")
else
  CACHE="$data/benchmark.ftds" GUIDE="$data/guide/policy.ckpt"
  INFLUENCE="$data/stage1/influence.json" refined="$data/stage2/refined.json"
  report_inputs=(--guide-dir "$data/guide" --influence "$INFLUENCE" --stage2-dir "$data/stage2")
fi

report() {
  # The synthetic images beside their nearest real samples, per family, and how far they drifted.
  if [ -f "$out/ftncfm_5/coreset.ftds" ]; then
    "$bin/ftncfm_distill/ftncfm_coreset_montage" --manifest "$out/ftncfm_5/coreset/manifest.json" \
      --coreset "$out/ftncfm_5/coreset.ftds" --dataset "$CACHE" \
      --out "$root/docs/images/coreset_montage_ftncfm_5.png" >"$out/ftncfm_5/montage.json"
  fi
  /usr/bin/python3 "$root/scripts/tables_report.py" --tables-dir "$out" \
    --full "$root/docs/results/full_data.json" --json "$root/docs/results/tables.json" \
    --markdown "$root/docs/results.md" --images "$root/docs/images" --commit "$commit" \
    "${report_inputs[@]}"
}
if [ "${REPORT_ONLY:-0}" = 1 ]; then
  keep_units save
  report
  exit 0
fi

if [ -n "${PIPELINE_INPUTS:-}" ]; then
  log "inputs: distill.launch's in $inputs_dir (guide, stage 1, stage 2)"
else
  pipeline_inputs "$data" "$bin" "$INPUT_THREADS" 42 16000
  if fresh "$refined" "$CACHE" "$GUIDE" "$INFLUENCE"; then
    log "stage 2: $refined is current"
  else
    log "stage 2 -> $refined"
    run_stage2 "$bin" "$CACHE" "$GUIDE" "$INFLUENCE" "$data/stage2" "$INPUT_THREADS"
  fi
fi

keep_units restore

# row_settings NAME: the method, ratio, weights, seeds and seed range of one row.
row_settings() {
  local name="$1"
  METHOD="" WEIGHTS="" DISTILL_ARGS="" ROW_SEEDS="$SEEDS" ROW_RANGE="$SEED_RANGE" ROW_EPISODES="$EPISODES"
  RATIO="0.$(printf '%02d' "${name##*_}")"
  [ "${name##*_}" = 10 ] && RATIO=0.10
  case "$name" in
    ftncfm_*) METHOD=ftncfm WEIGHTS="$refined" DISTILL_ARGS="--weight-field refined_weight" ;;
    no_contrast_*) METHOD=ftncfm WEIGHTS="$INFLUENCE" ;;
    random_weights_*) METHOD=random_weights WEIGHTS="$refined" DISTILL_ARGS="--weight-field refined_weight" ;;
    random_*) METHOD=random ;;
    topk_*) METHOD=topk WEIGHTS="$INFLUENCE" ;;
    uniform_ncfm_*) METHOD=uniform_ncfm ;;
    phase_ftncfm_*)
      # FT-NCFM with the refined weights' mass fixed per episode phase (docs/lab-log.md entry 5).
      mkdir -p "$out/$name"
      WEIGHTS="$out/$name/weights.json"
      fresh "$WEIGHTS" "$refined" || /usr/bin/python3 "$root/scripts/phase_balance.py" "$refined" \
        refined_weight "$PHASE_BINS" "$WEIGHTS" >"$out/$name/phase_balance.json"
      METHOD=ftncfm DISTILL_ARGS="--weight-field refined_weight"
      ;;
    beta_*)
      # The refinement's beta, re-applied to stage 2's deltas; one development seed.
      local beta="${name#beta_}"
      beta="${beta%_*}"
      mkdir -p "$out/$name"
      WEIGHTS="$out/$name/weights.json"
      fresh "$WEIGHTS" "$refined" ||
        /usr/bin/python3 "$root/scripts/reweight_beta.py" "$refined" "$beta" "$WEIGHTS"
      METHOD=ftncfm DISTILL_ARGS="--weight-field refined_weight" ROW_SEEDS=42 ROW_RANGE=development
      ROW_EPISODES="$DEV_EPISODES"
      ;;
    *) echo "unknown row '$name'" >&2; return 2 ;;
  esac
  # The synthesis settings every NCFM-path coreset shares (e.g. --synthesize-actions false).
  case "$METHOD" in ftncfm | random_weights | uniform_ncfm) DISTILL_ARGS="$DISTILL_ARGS ${NCFM_ARGS:-}" ;; esac
}

# The units of work: the central comparison (FT-NCFM, random and top-k at 5 %) first, then the
# other rows, each group seed-major, so an interrupted study has its most important rows whole.
central=" ftncfm_5 random_5 topk_5 "
units=()
for group in central other; do
  seed_order="$SEEDS"
  case " $SEEDS " in *" 42 "*) ;; *) seed_order="$SEEDS 42" ;; esac  # the beta sweep's seed
  for seed in $seed_order; do
    for name in $rows; do
      case "$central" in *" $name "*) [ "$group" = central ] || continue ;;
        *) [ "$group" = other ] || continue ;; esac
      row_settings "$name"
      for s in $ROW_SEEDS; do [ "$s" = "$seed" ] && units+=("$name:$seed"); done
    done
  done
done
log "phase $PHASE: ${#units[@]} row seeds (${units[*]}), $LANES at a time, $EPISODES episodes per task"

run_unit() {  # run_unit NAME SEED
  local name="$1" seed="$2"
  row_settings "$name"
  if [ -f "$out/$name/seed$seed/evaluation.json" ] && [ -f "$out/$name/row.json" ] &&
    grep -q "\"$seed\"" "$out/$name/row.json"; then
    log "$name seed $seed: done, kept"
    return 0
  fi
  log "$name seed $seed: start ($METHOD at $RATIO, $ROW_RANGE range)"
  DATASET="$CACHE" GUIDE="$GUIDE" WEIGHTS="$WEIGHTS" DISTILL_ARGS="$DISTILL_ARGS" \
    SEED_RANGE="$ROW_RANGE" EPISODES="$ROW_EPISODES" THREADS=1 \
    bash "$root/scripts/coreset_row.sh" "$out/$name" "$METHOD" "$RATIO" "$seed" \
    >>"$out/$name.log" 2>&1 || { log "$name seed $seed: FAILED (see $out/$name.log)"; return 1; }
  log "$name seed $seed: done ($(tail -n 2 "$out/$name.log" | head -n 1))"
  keep_units save >/dev/null
}

failed=0
running=0
for unit in "${units[@]}"; do
  run_unit "${unit%%:*}" "${unit##*:}" &
  running=$((running + 1))
  if [ "$running" -ge "$LANES" ]; then
    wait -n || failed=1
    running=$((running - 1))
  fi
done
while [ "$running" -gt 0 ]; do
  wait -n || failed=1
  running=$((running - 1))
done
keep_units save
[ "${REPORT:-1}" = 0 ] || report
[ "$failed" = 0 ] || { log "some rows failed (their logs are in $out)"; exit 1; }
log "done: $out$([ "${REPORT:-1}" = 0 ] || echo ", docs/results/tables.json")"
