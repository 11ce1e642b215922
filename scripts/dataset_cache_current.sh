#!/usr/bin/env bash
# Exit 0 when FILE is a data set cache of the format version this tree writes (kDatasetCacheVersion in
# ftncfm_core/dataset_cache.h), so scripts re-ingest caches an older build wrote instead of failing.
set -eo pipefail
file="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ -f "$file" ] || exit 1
want=$(sed -n 's/^constexpr uint32_t kDatasetCacheVersion = \([0-9]*\);/\1/p' \
  "$root/src/ftncfm_core/include/ftncfm_core/dataset_cache.h")
have=$(od -An -tu4 -j8 -N4 "$file" | tr -d ' ')
[ -n "$want" ] && [ "$have" = "$want" ]
