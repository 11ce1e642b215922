#!/usr/bin/env bash
# `make bench`: every throughput benchmark, each writing its JSON under docs/results/ (the numbers
# the docs quote). Run on a quiet machine; each JSON records the load average it saw.
#   BENCHES="sim train ingest influence distill" (default: all; ingest writes bags of 0.25, 1 and 2 GB
#   under $BENCH_DIR, default /tmp/ftncfm_bench, and takes the longest).
set -eo pipefail
root="$(pwd)"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
results="$root/docs/results"
BENCHES="${BENCHES:-sim train ingest influence distill}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
log() { echo "[bench $(date +%H:%M:%S)] $*"; }
for bench in $BENCHES; do
  case "$bench" in
    sim)
      log "sim_bench -> $results/sim_bench.json"
      "$bin/ftncfm_sim/sim_bench" ;;
    train)
      log "train_bench -> $results/train_bench.json (+ ingest_bench.json train_samples_per_second)"
      "$bin/ftncfm_models/train_bench" --threads 2 --runs 5 --steps 10 --batch 256 \
        --out "$results/train_bench.json"
      /usr/bin/python3 "$root/scripts/merge_train_bench.py" ;;
    ingest)
      log "ingest_bench -> $results/ingest_bench.json"
      "$bin/ftncfm_ingest/ingest_bench" --sizes 0.25,1,2,4 --dir "${BENCH_DIR:-/tmp/ftncfm_bench}" \
        --out "$results/ingest_bench.json"
      /usr/bin/python3 "$root/scripts/merge_train_bench.py" ;;
    influence)
      log "influence_bench -> $results/influence_bench.json"
      "$bin/ftncfm_influence/influence_bench" --threads 1
      /usr/bin/python3 "$root/scripts/stamp_commit.py" "$results/influence_bench.json" \
        "BENCHES=influence make bench" "$root" ;;
    distill)
      # The benchmark set's shape (9 tasks of about 5,518 training samples, D = 64 + 4 from the
      # default guide) at the default parameters (docs/distill.md, "Choosing the defaults").
      log "distill_bench -> $results/distill_bench.json"
      "$bin/ftncfm_distill/distill_bench" --tasks 9 --real 5518 --dim 68 --frequencies 1024 \
        --synthetic 32 --ratio 0.05 --ratios 0.01,0.10 --real-side sampled --real-batch 256 \
        --threads 1 --runs 25 --warmup 5 --out "$results/distill_bench.json" >/dev/null
      /usr/bin/python3 "$root/scripts/stamp_commit.py" "$results/distill_bench.json" \
        "BENCHES=distill make bench" "$root"
      ;;
    *)
      echo "bench.sh: unknown benchmark '$bench' (sim, train, ingest, influence, distill)" >&2
      exit 2 ;;
  esac
done
log "done"
