#!/usr/bin/env bash
# lane18.sh ROW:PART ... : entry 18's units (e.g. labels_kept:actions:5), kept in git.
cd /work/main
export GUIDE=data/pipeline_time/pipeline/guide.ckpt WEIGHTS=data/pipeline_time/pipeline/coreset/weights_from_topic.json
for unit in "$@"; do
  IFS=: read -r name part s <<<"$unit"
  DISTILL_ARGS="--weight-field refined_weight --probability-mapping shift_min --synthesize-$part false" \
  SEED_RANGE=development EPISODES=20 THREADS=1 DATASET=data/benchmark.ftds \
    KEEP_UNITS_INTO=docs/results/lab/units \
    bash scripts/with-ros.sh bash scripts/coreset_row.sh data/tables_lab/seeds10_${name}_shift_min_5 ftncfm 0.05 "$s" \
    >> logs/s18/unit18_${name}_$s.log 2>&1 || echo "unit $unit failed" >> logs/s18/lanes.err
done
