# The two seed ranges of the benchmark (docs/benchmark.md, "Seed ranges"), picked by name:
#   source scripts/seed_ranges.sh; seed_range development   -> sets RANGE_TRAIN_SEEDS, RANGE_EVAL_SEED_BASE
# development: every tuning decision (recipes, budgets, defaults) is made on it.
# reporting: only the figures of record; nothing is tuned on it.
seed_range() {
  case "$1" in
    development)
      RANGE_TRAIN_SEEDS="42 123 1024"
      RANGE_EVAL_SEED_BASE=1000000000
      ;;
    reporting)
      RANGE_TRAIN_SEEDS="101 202 303"
      RANGE_EVAL_SEED_BASE=2000000000
      ;;
    *)
      echo "unknown seed range '$1' (development or reporting)" >&2
      return 2
      ;;
  esac
}
