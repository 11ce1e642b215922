# The inputs every stage-2 and coreset study starts from, made the way the pipeline makes them and
# kept when current: the benchmark bags, their cache, the guide model (10 % of the full-data
# recipe's steps, with that recipe and one thread, as distill.launch's train_node trains it: the
# same checkpoint, byte for byte, under scripts/pinned_kernels.sh) and stage 1's influence results.
# Sourced by contrast_validation.sh and tables.sh:
#   source scripts/pipeline_inputs.sh
#   pipeline_inputs DATA_DIR BIN_DIR THREADS SEED STANDARD_STEPS
# sets CACHE, GUIDE and INFLUENCE (paths under DATA_DIR) and logs through the caller's log().

# fresh OUT IN...: OUT exists and is newer than every IN.
fresh() {
  local out="$1"
  shift
  [ -f "$out" ] || return 1
  for f in "$@"; do [ "$f" -nt "$out" ] && return 1; done
  return 0
}

pipeline_inputs() {
  local data="$1" bin="$2" threads="$3" seed="$4" standard_steps="$5"
  local root
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  log "inputs 1/4: benchmark demonstrations ($data/benchmark)"
  "$bin/ftncfm_sim/ftncfm_record" --set benchmark --dir "$data/benchmark"

  CACHE="$data/benchmark.ftds"
  if fresh "$CACHE" "$data"/benchmark/*.bag && bash "$root/scripts/dataset_cache_current.sh" "$CACHE"; then
    log "inputs 2/4: ingest: $CACHE is current"
  else
    log "inputs 2/4: ingest -> $CACHE"
    "$bin/ftncfm_ingest/ftncfm_ingest" -o "$CACHE" "$data"/benchmark/*.bag >"$data/ingest.log" 2>&1
  fi

  local guide_dir="$data/guide"
  GUIDE="$guide_dir/policy.ckpt"
  mkdir -p "$guide_dir"
  # The guide's settings, kept beside it: a guide made with other settings (before session 18 the
  # command's own defaults, batch 256 and lr 1e-4) is not current.
  # shellcheck source=train_recipe.sh
  source "$root/scripts/train_recipe.sh"
  recipe_args
  local guide_args=("${RECIPE_ARGS[@]}" --threads "${GUIDE_THREADS:-1}" --seed "$seed"
    --guide-of "$standard_steps" --guide-fraction 0.10)
  local same_settings=false
  [ "$(cat "$guide_dir/settings.txt" 2>/dev/null)" = "${guide_args[*]}" ] && same_settings=true
  if fresh "$GUIDE" "$CACHE" && $same_settings; then
    log "inputs 3/4: guide: $GUIDE is current"
  else
    log "inputs 3/4: guide: 10 % of $standard_steps steps (seed $seed) -> $GUIDE"
    local resume=()
    $same_settings && [ -f "$guide_dir/state.ckpt" ] && [ "$guide_dir/state.ckpt" -nt "$CACHE" ] &&
      resume=(--resume "$guide_dir/state.ckpt")
    echo "${guide_args[*]}" >"$guide_dir/settings.txt"
    "$bin/ftncfm_models/ftncfm_train" --data "$CACHE" "${guide_args[@]}" --out "$GUIDE" \
      --state "$guide_dir/state.ckpt" --checkpoint-every 200 --result "$guide_dir/result.json" \
      "${resume[@]}" >>"$guide_dir/train.log" 2>&1
  fi

  INFLUENCE="$data/stage1/influence.json"
  if fresh "$INFLUENCE" "$CACHE" "$GUIDE"; then
    log "inputs 4/4: stage 1: $INFLUENCE is current"
  else
    log "inputs 4/4: stage 1 -> $INFLUENCE"
    mkdir -p "$data/stage1"
    "$bin/ftncfm_influence/ftncfm_influence" --data "$CACHE" --model "$GUIDE" --out "$INFLUENCE" \
      --threads "$threads" --seed "$seed" >"$data/stage1/influence.log" 2>&1
  fi
}

# run_stage2 BIN CACHE MODEL INFLUENCE DIR THREADS: stage 2 (counterexamples and refinement) with
# MODEL's gradients -> DIR/{refined.json, validation.json, bench.json, contrast.log}; resumes from
# the journal beside refined.json.
run_stage2() {
  local bin="$1" cache="$2" model="$3" influence="$4" dir="$5" threads="$6"
  mkdir -p "$dir"
  "$bin/ftncfm_contrast/ftncfm_contrast" --dataset-path "$cache" --model-path "$model" \
    --influence "$influence" --output-path "$dir/refined.json" --threads "$threads" \
    --validation-json "$dir/validation.json" --bench-json "$dir/bench.json" \
    2>"$dir/contrast.log"
}
