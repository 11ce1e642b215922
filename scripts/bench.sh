#!/usr/bin/env bash
# `make bench`: every throughput benchmark, each writing its JSON under docs/results/ (the numbers
# the docs quote). Run on a quiet machine; each JSON records the load average it saw.
#   BENCHES="sim train ingest influence" (default: all; ingest writes bags of 0.25, 1 and 2 GB
#   under $BENCH_DIR, default /tmp/ftncfm_bench, and takes the longest).
set -eo pipefail
root="$(pwd)"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
results="$root/docs/results"
BENCHES="${BENCHES:-sim train ingest influence}"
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
      "$bin/ftncfm_ingest/ingest_bench" --sizes 0.25,1,2 --dir "${BENCH_DIR:-/tmp/ftncfm_bench}" \
        --out "$results/ingest_bench.json"
      /usr/bin/python3 "$root/scripts/merge_train_bench.py" ;;
    influence)
      log "influence_bench -> $results/influence_bench.json"
      "$bin/ftncfm_influence/influence_bench" --threads 1 ;;
    *)
      echo "bench.sh: unknown benchmark '$bench' (sim, train, ingest, influence)" >&2
      exit 2 ;;
  esac
done
log "done"
