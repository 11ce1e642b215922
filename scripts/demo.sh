#!/usr/bin/env bash
# The main job on the embedded default data. The pipeline is being built stage by stage: this runs
# every stage that exists today and says which ones do not exist yet.
# Environment: FTNCFM_DATA (default ./data), DEMO_TRAIN_STEPS (default 300), DEMO_EPISODES (default 3).
set -eo pipefail
root="$(pwd)"
data="${FTNCFM_DATA:-$root/data}"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
steps="${DEMO_TRAIN_STEPS:-300}"
episodes="${DEMO_EPISODES:-3}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
out="$data/demo_run"
mkdir -p "$out"

echo "[demo] stages today: 1 record demonstrations -> 2 ingest -> 3 train a policy -> 4 closed-loop evaluation."
echo "[demo] not wired into the demo yet: LiSSA influence, counterexamples, NCFM distillation (later issues)."

echo "[demo] 1/4 demonstration data set 'demo' (scripted experts, fixed seeds, cached in $data/demo)"
"$bin/ftncfm_sim/ftncfm_record" --set demo --dir "$data/demo"
first_bag=$(ls "$data"/demo/*.bag | head -n 1)
echo "[demo] $(ls "$data"/demo/*.bag | wc -l) bags; the first one:"
rosbag info "$first_bag"

cache="$data/demo.ftds"
newest_bag=$(ls -t "$data"/demo/*.bag | head -n 1)
if bash scripts/dataset_cache_current.sh "$cache" && [ "$cache" -nt "$newest_bag" ]; then
  echo "[demo] 2/4 ingest: $cache is up to date"
else
  echo "[demo] 2/4 ingest the bags into the data set cache $cache"
  "$bin/ftncfm_ingest/ftncfm_ingest" -o "$cache" "$data"/demo/*.bag
fi

echo "[demo] 3/4 train a policy for $steps steps on the demo set (a short budget: a demo, not the baseline)"
"$bin/ftncfm_models/ftncfm_train" --data "$cache" --out "$out/policy.ckpt" --result "$out/train.json" \
  --threads 2 --seed 42 --lr 5e-4 --batch 64 --budget-steps "$steps" --log-every 50

echo "[demo] 4/4 closed-loop evaluation ($episodes evaluation seeds per task, disjoint from demo seeds)"
"$bin/ftncfm_sim/ftncfm_evaluate" --policy expert --policy random --episodes "$episodes"
"$bin/ftncfm_sim/ftncfm_evaluate" --policy "checkpoint:$out/policy.ckpt" --name demo_policy \
  --episodes "$episodes"
echo "[demo] done. The full-data baseline: make baseline (docs/results.md)."
