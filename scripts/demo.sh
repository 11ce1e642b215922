#!/usr/bin/env bash
# The main job on the embedded default data. The pipeline is being built stage by stage: this runs
# every stage that exists today and says which ones do not exist yet.
set -eo pipefail
root="$(pwd)"
data="${FTNCFM_DATA:-$root/data}"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"

echo "[demo] stages today: 1 record demonstrations -> 2 closed-loop evaluation of expert and random."
echo "[demo] not built yet: ingest, training, LiSSA influence, counterexamples, NCFM distillation."

echo "[demo] 1/2 demonstration data set 'demo' (scripted experts, fixed seeds, cached in $data/demo)"
"$bin/ftncfm_contrast/ftncfm_record" --set demo --dir "$data/demo"
first_bag=$(ls "$data"/demo/*.bag | head -n 1)
echo "[demo] $(ls "$data"/demo/*.bag | wc -l) bags; the first one:"
rosbag info "$first_bag"

echo "[demo] 2/2 closed-loop evaluation (5 evaluation seeds per task, disjoint from demo seeds)"
"$bin/ftncfm_contrast/ftncfm_evaluate" --policy expert --policy random --episodes 5
echo "[demo] done."
