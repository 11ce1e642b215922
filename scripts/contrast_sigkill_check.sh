#!/usr/bin/env bash
# Stage 2 killed with SIGKILL mid-run and started again: the rerun takes the elites already done
# from the journal and must give exactly the records of an uninterrupted run (docs/reliability.md).
# Needs the outputs of scripts/contrast_validation.sh (data/benchmark.ftds, data/guide,
# data/stage1/influence.json, data/stage2/refined.json, made with THREADS=2).
#   bash scripts/with-ros.sh bash scripts/contrast_sigkill_check.sh [KILL_AFTER_ELITES]
set -eo pipefail
data="${FTNCFM_DATA:-data}"
bin="${ROS_DEVEL_DIR:-$(pwd)/devel}/lib"
kill_after="${1:-200}"
source scripts/pinned_kernels.sh
export OMP_WAIT_POLICY=PASSIVE
export GLIBC_TUNABLES="${GLIBC_TUNABLES:-glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=17179869184}"
dir="$data/stage2_kill"
out="$dir/refined.json"
mkdir -p "$dir"
rm -f "$out" "$out.journal"
cmd=("$bin/ftncfm_contrast/ftncfm_contrast" --dataset-path "$data/benchmark.ftds"
  --model-path "$data/guide/policy.ckpt" --influence "$data/stage1/influence.json"
  --output-path "$out" --threads 2)
"${cmd[@]}" >"$dir/run1.log" 2>&1 &
pid=$!
lines() { [ -f "$out.journal" ] && wc -l <"$out.journal" || echo 0; }
while [ "$(lines)" -le "$kill_after" ]; do
  kill -0 "$pid" 2>/dev/null || { echo "the run ended before $kill_after elites"; exit 1; }
  sleep 0.2
done
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
echo "SIGKILL after $(($(lines) - 1)) elites in the journal; output written: $([ -f "$out" ] && echo yes || echo no)"
"${cmd[@]}" >"$dir/run2.log" 2>&1
echo "rerun: exit 0, journal left: $([ -f "$out.journal" ] && echo yes || echo no)"
/usr/bin/python3 - "$data/stage2/refined.json" "$out" <<'PY'
import json, sys
a, b = (json.load(open(p))["records"] for p in sys.argv[1:])
keys = ["score_i", "score_contrast", "delta", "refined_weight", "sampling_probability",
        "counterexample_template", "counterexample_description"]
diff = sum(1 for x, y in zip(a, b) for k in keys if x[k] != y[k]) + abs(len(a) - len(b))
print("records: %d; fields differing from the uninterrupted run: %d" % (len(b), diff))
sys.exit(1 if diff else 0)
PY
