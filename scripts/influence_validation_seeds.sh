#!/usr/bin/env bash
# influence_validation on several guide seeds (issue 16 item 5): one run per seed, each training
# its own guide (`--guide-seed S`) on the demo set, then scripts/influence_validation_seeds.py
# writes docs/results/influence_validation.json: the default seed's run plus "over_guide_seeds"
# (per key and for the LiSSA scale: every seed, mean, min, max). The demo set is recorded and
# ingested into DATA/demo.ftds when missing. Resumable: a seed whose JSON exists is kept.
#   bash scripts/with-ros.sh bash scripts/influence_validation_seeds.sh
# Environment: SEEDS (default "42 123 1024"; the first is the default guide seed), THREADS (2),
#   FTNCFM_DATA (data), OUT (DATA/influence_validation), RESULT (docs/results/influence_validation.json),
#   COMMIT (default: HEAD; the commit whose build made kept runs, when they predate HEAD)
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${ROS_DEVEL_DIR:-$root/devel}/lib"
data="${FTNCFM_DATA:-$root/data}"
seeds="${SEEDS:-42 123 1024}"
threads="${THREADS:-2}"
out="${OUT:-$data/influence_validation}"
result="${RESULT:-$root/docs/results/influence_validation.json}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
log() { echo "[influence_validation_seeds $(date +%H:%M:%S)] $*"; }
mkdir -p "$out"
if [ ! -f "$data/demo.ftds" ]; then
  log "demo set -> $data/demo.ftds"
  "$bin/ftncfm_sim/ftncfm_record" --set demo --dir "$data/demo"
  "$bin/ftncfm_ingest/ftncfm_ingest" -o "$data/demo.ftds" "$data"/demo/*.bag >"$out/ingest.log" 2>&1
fi
runs=()
for seed in $seeds; do
  runs+=("$out/seed$seed.json")
  if [ -f "$out/seed$seed.json" ]; then
    log "guide seed $seed: kept ($out/seed$seed.json)"
    continue
  fi
  log "guide seed $seed -> $out/seed$seed.json"
  "$bin/ftncfm_influence/influence_validation" --dataset "$data/demo.ftds" --guide-seed "$seed" \
    --threads "$threads" --out "$out/seed$seed.json.partial" >"$out/seed$seed.log" 2>&1 ||
    { tail "$out/seed$seed.log"; exit 1; }
  mv "$out/seed$seed.json.partial" "$out/seed$seed.json"
done
first="${seeds%% *}"
commit="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
git -C "$root" diff --quiet HEAD 2>/dev/null || commit="$commit+dirty"
/usr/bin/python3 "$root/scripts/influence_validation_seeds.py" "${runs[@]}" --default-seed "$first" \
  --out "$result" --commit "${COMMIT:-$commit}"
log "wrote $result"
