#!/usr/bin/env bash
# Is training bit for bit reproducible, and what breaks it? (issue 10, item 4)
# Trains the same short run (demo data set cache, seed 42, 1 thread) under several settings and
# compares the weights' fingerprints (ftncfm_train --result: weights_fnv1a64). The settings stand
# in for "another machine": a CPU without AVX-512 runs LibTorch's AVX2 kernels, OpenBLAS's Haswell
# kernels and oneDNN's AVX2 code, which the pinning variables select here on purpose.
#   bash scripts/with-ros.sh bash scripts/reproducibility_check.sh [CACHE] [STEPS]
# Writes docs/results/reproducibility.json.
set -eo pipefail
root="$(pwd)"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib/ftncfm_models/ftncfm_train"
cache="${1:-$root/data/demo.ftds}"
steps="${2:-200}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# The pinning of record (docs/models.md, "Reproducibility"): kernels every x86-64 CPU with AVX2 runs.
pinned=(ATEN_CPU_CAPABILITY=avx2 OPENBLAS_CORETYPE=Haswell ONEDNN_MAX_CPU_ISA=AVX2)
declare -A settings=(
  [default_a]=""
  [default_b]=""
  [threads_2]="THREADS=2"
  [aten_default]="ATEN_CPU_CAPABILITY=default"
  [aten_avx2]="ATEN_CPU_CAPABILITY=avx2"
  [openblas_haswell]="OPENBLAS_CORETYPE=Haswell"
  [onednn_avx2]="ONEDNN_MAX_CPU_ISA=AVX2"
  [pinned_a]="${pinned[*]}"
  [pinned_b]="${pinned[*]}"
  [pinned_threads_2]="${pinned[*]} THREADS=2"
)
order=(default_a default_b threads_2 aten_default aten_avx2 openblas_haswell onednn_avx2
  pinned_a pinned_b pinned_threads_2)
for name in "${order[@]}"; do
  threads=1
  envs=()
  for item in ${settings[$name]}; do
    if [[ $item == THREADS=* ]]; then threads="${item#THREADS=}"; else envs+=("$item"); fi
  done
  start=$(date +%s.%N)
  env "${envs[@]}" "$bin" --data "$cache" --out "$work/$name.ckpt" --result "$work/$name.json" \
    --seed 42 --threads "$threads" --lr 5e-4 --batch 64 --budget-steps "$steps" \
    --eval-every "$steps" --log-every "$steps" >"$work/$name.log" 2>&1
  end=$(date +%s.%N)
  echo "$name $(echo "$end - $start" | bc)" >>"$work/times"
  echo "[reproducibility] $name: $(grep -o '"weights_fnv1a64": "[0-9a-f]*"' "$work/$name.json")"
done
/usr/bin/python3 - "$work" "$cache" "$steps" "$root/docs/results/reproducibility.json" \
  "${pinned[*]}" <<'PY'
import json, os, subprocess, sys
work, cache, steps, out, pinned = sys.argv[1:]
times = dict(line.split() for line in open(os.path.join(work, "times")))
runs = {}
for name in times:
    r = json.load(open(os.path.join(work, name + ".json")))
    runs[name] = {"weights_fnv1a64": r["weights_fnv1a64"], "final_val_loss": r["final_val_loss"],
                  "threads": r["threads"], "seconds": float(times[name])}
ref = runs["default_a"]
for name, r in runs.items():
    r["same_weights_as_default"] = r["weights_fnv1a64"] == ref["weights_fnv1a64"]
    r["val_loss_rel_diff_to_default"] = abs(r["final_val_loss"] - ref["final_val_loss"]) / ref["final_val_loss"]
commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "")
flags = next((l.split(":", 1)[1].split() for l in open("/proc/cpuinfo") if l.startswith("flags")), [])
result = {
    "dataset": os.path.basename(cache), "steps": int(steps), "seed": 42, "commit": commit,
    "cpu": cpu, "avx512f": "avx512f" in flags, "pinned_environment": pinned.split(),
    "repeatable_same_settings": runs["default_a"]["weights_fnv1a64"] == runs["default_b"]["weights_fnv1a64"]
        and runs["pinned_a"]["weights_fnv1a64"] == runs["pinned_b"]["weights_fnv1a64"],
    "runs": runs,
}
with open(out, "w") as f:
    json.dump(result, f, indent=2)
    f.write("\n")
print(json.dumps({k: (v["weights_fnv1a64"], round(v["val_loss_rel_diff_to_default"], 8), round(v["seconds"], 1)) for k, v in runs.items()}, indent=1))
PY
