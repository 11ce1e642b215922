#!/usr/bin/env bash
# `make scaling`: how each stage's cost grows with the data (issue 16 item 7). The pipeline of
# `make pipeline-time` without the full-data training, on the benchmark set at 1x, 2x and 4x its
# episodes (200, 400, 800 per task: the added episodes are new seeds of the same recorder), each
# into data/scaling/x<S> with its stage seconds and its nodes' resident memory, then
# scripts/scaling.py: docs/results/scaling.json (sizes, per stage seconds, log-log slope, peak RSS)
# and docs/results/scaling.md (the table and the projection to 1 M samples). Hours on 2 cores
# (recording the 4x set alone is about 15 minutes); resumable: a finished size is kept (its
# pipeline_time.json), an interrupted one resumes its current stages (their seconds are kept).
# Run it with nothing else on the machine. Environment: SCALES (default "1 2 4"), OUT (default
# data/scaling), WORKERS_PROJECTED (default "1 2 8 32": K of the projection).
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$(realpath -m "${OUT:-data/scaling}")"
scales="${SCALES:-1 2 4}"
log() { echo "[scaling] $(date +%H:%M:%S) $*"; }
runs=()
for scale in $scales; do
  dir="$out/x$scale"
  runs+=("$dir/pipeline_time.json")
  if [ -f "$dir/pipeline_time.json" ]; then
    log "x$scale: done, kept ($dir/pipeline_time.json)"
    continue
  fi
  log "x$scale: $((200 * scale)) episodes per task -> $dir"
  OUT="$dir" EPISODES=$((200 * scale)) FULL_DATA=false JSON="$dir/pipeline_time.json.partial" \
    TABLE="$dir/pipeline_time.md" bash "$root/scripts/pipeline_time.sh"
  mv "$dir/pipeline_time.json.partial" "$dir/pipeline_time.json"
done
/usr/bin/python3 "$root/scripts/scaling.py" "${runs[@]}" --json "$root/docs/results/scaling.json" \
  --table "$root/docs/results/scaling.md" --workers ${WORKERS_PROJECTED:-1 2 8 32}
log "wrote docs/results/scaling.json and docs/results/scaling.md"
