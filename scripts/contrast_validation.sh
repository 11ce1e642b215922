#!/usr/bin/env bash
# Stage 2 on the benchmark set with the default guide model (issue 11): writes
# docs/results/contrast_validation.json and docs/results/contrast_bench.json from one run of
# ftncfm_contrast. Resumable: each step is skipped when its output exists and is newer than its
# inputs (recording, ingest, the guide, stage 1), so an interrupted run continues where it stopped.
#   bash scripts/with-ros.sh bash scripts/contrast_validation.sh
# Environment: FTNCFM_DATA (default data), THREADS (torch threads, default 2), STANDARD_STEPS (the
# full-data recipe's step count the guide takes 10 % of, default 16000: development seed 42 of
# docs/results/lab/full_data_development_lever1.json), SEED (guide and stage-1 seed, default 42),
# CONTRAST_GUIDE (the model stage 2 scores with, default the guide; another one is an
# investigation, written to docs/results/lab/ instead), OUT_NAME (the results' name stem there).
set -eo pipefail
root="$(pwd)"
data="${FTNCFM_DATA:-$root/data}"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
THREADS="${THREADS:-2}"
STANDARD_STEPS="${STANDARD_STEPS:-16000}"
SEED="${SEED:-42}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
source "$root/scripts/pinned_kernels.sh"
export GLIBC_TUNABLES="${GLIBC_TUNABLES:-glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=17179869184}"
log() { echo "[contrast $(date +%H:%M:%S)] $*"; }
# shellcheck source=pipeline_inputs.sh
source "$root/scripts/pipeline_inputs.sh"
commit="$(git -C "$root" rev-parse HEAD 2>/dev/null || echo unknown)"
git -C "$root" diff --quiet HEAD 2>/dev/null || commit="$commit+dirty"

pipeline_inputs "$data" "$bin" "$THREADS" "$SEED" "$STANDARD_STEPS"
cache="$CACHE" guide="$GUIDE" influence="$INFLUENCE"

CONTRAST_GUIDE="${CONTRAST_GUIDE:-$guide}"
stage2="$data/stage2"
results="$root/docs/results"
names=(contrast_validation contrast_bench)
if [ "$CONTRAST_GUIDE" != "$guide" ]; then
  stage2="$data/stage2_$(basename "$(dirname "$CONTRAST_GUIDE")")"
  results="$root/docs/results/lab"
  names=("${OUT_NAME:-contrast_other_guide}_validation" "${OUT_NAME:-contrast_other_guide}_bench")
fi
refined="$stage2/refined.json"
mkdir -p "$stage2"
log "stage 2 with $CONTRAST_GUIDE -> $refined"
start=$(date +%s)
run_stage2 "$bin" "$cache" "$CONTRAST_GUIDE" "$influence" "$stage2" "$THREADS"
/usr/bin/python3 "$root/scripts/contrast_analysis.py" --json "$refined" >"$stage2/per_family.json"
wall=$(($(date +%s) - start))
# The results with what produced them (command, data set, guide, commit, load).
/usr/bin/python3 - "$stage2" "$results" "$commit" "$wall" "$cache" "$CONTRAST_GUIDE" \
  "$influence" "$THREADS" "${names[0]}" "${names[1]}" "$guide" <<'EOF'
import json, os, sys
stage2, results, commit, wall, cache, guide, influence, threads, vname, bname, stage1_guide = sys.argv[1:]
with open(os.path.join(stage2, "validation.json")) as f:
    validation = json.load(f)
with open(os.path.join(stage2, "bench.json")) as f:
    bench = json.load(f)
with open(os.path.join(stage2, "per_family.json")) as f:
    validation["per_family"] = json.load(f)
with open(cache, "rb") as f:
    prefix = f.read(32)
dataset_id = "%016x" % int.from_bytes(prefix[24:32], "little")
provenance = {
    "command": "bash scripts/with-ros.sh bash scripts/contrast_validation.sh",
    "commit": commit,
    "dataset_id": dataset_id,
    "guide": guide,
    "stage1_guide": stage1_guide,
    "influence": influence,
    "threads": int(threads),
    "wall_seconds": int(wall),
    "load_average_at_end": os.getloadavg()[0],
}
validation["provenance"] = provenance
bench["provenance"] = provenance
os.makedirs(results, exist_ok=True)
for name, doc in ((vname, validation), (bname, bench)):
    with open(os.path.join(results, name + ".json"), "w") as f:
        json.dump(doc, f, indent=1, sort_keys=True)
        f.write("\n")
print(json.dumps(validation, indent=1))
EOF
log "done: $results/${names[0]}.json, $results/${names[1]}.json (${wall} s)"
