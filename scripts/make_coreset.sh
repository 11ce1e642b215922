# make_coreset OUT METHOD RATIO: OUT/coreset/ (ftncfm_distill, timed into OUT/distill_seconds.txt)
# and OUT/coreset.ftds (its bag through the normal ingest, at the model's input size, which the
# bag already has), each kept when it exists and is current. Sourced by coreset_row.sh and
# screen_coreset.sh; reads bin, DATASET, GUIDE, WEIGHTS, DISTILL_ARGS, DISTILL_SEED (42) and
# THREADS, and logs through the caller's log().
make_coreset() {
  local out="$1" method="$2" ratio="$3"
  # DISTILL_ARGS is split into flags on purpose.
  # shellcheck disable=SC2206
  local args=(--dataset "$DATASET" --method "$method" --ratio "$ratio" --seed "${DISTILL_SEED:-42}"
    --threads "$THREADS" --out "$out/coreset" --checkpoint "$out/distill.ckpt" ${DISTILL_ARGS:-})
  [ -n "${GUIDE:-}" ] && args+=(--guide "$GUIDE")
  [ -n "${WEIGHTS:-}" ] && args+=(--weights "$WEIGHTS")
  if [ -f "$out/coreset/manifest.json" ]; then
    log "1/4 coreset: $out/coreset kept"
  else
    log "1/4 coreset: $method at $ratio -> $out/coreset"
    local start
    start=$(date +%s.%N)
    "$bin/ftncfm_distill/ftncfm_distill" "${args[@]}" 2>&1 | tr '\r' '\n' |
      grep -v '^iteration' >>"$out/distill.log" || { tail "$out/distill.log"; return 1; }
    /usr/bin/python3 -c "print($(date +%s.%N) - $start)" >"$out/distill_seconds.txt"
  fi
  if [ -f "$out/coreset.ftds" ] && [ "$out/coreset.ftds" -nt "$out/coreset/manifest.json" ]; then
    log "2/4 ingest: $out/coreset.ftds kept"
  else
    log "2/4 ingest -> $out/coreset.ftds"
    "$bin/ftncfm_ingest/ftncfm_ingest" -o "$out/coreset.ftds" --segmentation markers \
      "$out/coreset/coreset.bag" >>"$out/ingest.log" 2>&1 || { tail "$out/ingest.log"; return 1; }
  fi
}
