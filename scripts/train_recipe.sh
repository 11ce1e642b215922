# The training recipe of record as ftncfm_train flags (docs/results.md, "Training settings";
# config/train.yaml of ftncfm_models equals it, scripts/check_recipe.py checks that), each value
# overridable by its environment variable. Sourced by the scripts that train with it.
#   recipe_args; ftncfm_train "${RECIPE_ARGS[@]}" ...
recipe_args() {
  RECIPE_ARGS=(--lr "${LR:-5e-4}" --batch "${BATCH:-64}" --max-steps "${MAX_STEPS:-16000}"
    --eval-every "${EVAL_EVERY:-100}" --patience "${PATIENCE:-20}" --lr-decays "${LR_DECAYS:-1}"
    --lr-decay-factor "${LR_DECAY_FACTOR:-0.1}"
    --lr-decay-latest-step "${LR_DECAY_LATEST_STEP:-12000}")
}
