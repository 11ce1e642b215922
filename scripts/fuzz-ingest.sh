#!/usr/bin/env bash
# libFuzzer over ingest's message decoding (src/ftncfm_ingest/src/decode_fuzz.h), with Debian's
# clang: ASan + UBSan, an RSS and a per-allocation limit, a per-input timeout. Starts from the
# committed corpus (src/ftncfm_ingest/test/fuzz_corpus) plus fresh seeds; new inputs it finds go
# to BUILD_DIR/fuzz/corpus, a crash's input to BUILD_DIR/fuzz/ (see docs/reliability.md).
#   scripts/fuzz-ingest.sh BUILD_DIR DEVEL_DIR   (FUZZ_SECONDS, default 300; FUZZ_JOBS, default 1)
set -eo pipefail
build_dir="$(realpath "$1")"
devel_dir="$(realpath "$2")"
seconds="${FUZZ_SECONDS:-300}"
jobs="${FUZZ_JOBS:-1}"
pkg=src/ftncfm_ingest
out="$build_dir/fuzz"
mkdir -p "$out/corpus"
command -v clang++ >/dev/null || { echo "fuzz: clang++ missing (the clang package)" >&2; exit 1; }

# The decoders compiled with coverage instrumentation; ROS serialization and OpenCV as installed.
clang++ -std=c++17 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined \
  -fno-sanitize-recover=undefined -I"$pkg/include" -I"$pkg/src" -Isrc/ftncfm_core/include \
  -I/usr/include/opencv4 \
  "$pkg/test/fuzz/decode_fuzzer.cpp" "$pkg/src/decode_fuzz.cpp" "$pkg/src/serialized_bounds.cpp" \
  "$pkg/src/message_definition.cpp" "$pkg/src/numeric_field_reader.cpp" \
  "$pkg/src/image_decode.cpp" \
  -lroscpp_serialization -lrostime -lopencv_imgcodecs -lopencv_imgproc -lopencv_core \
  -o "$out/decode_fuzzer"

"$devel_dir/lib/ftncfm_ingest/ingest_fuzz_seeds" "$out/corpus" >/dev/null
cp "$pkg"/test/fuzz_corpus/* "$out/corpus/"
echo "[fuzz] $seconds s, $jobs job(s), corpus $out/corpus ($(ls "$out/corpus" | wc -l) inputs)"
cd "$out"
# -malloc_limit_mb: no single allocation over 256 MB (a length field taken at its word would ask
# for GBs); -rss_limit_mb: the whole process under 2 GB; -timeout: 5 s per input is a hang.
set +e
./decode_fuzzer -max_total_time="$seconds" -jobs="$jobs" -workers="$jobs" -print_final_stats=1 \
  -rss_limit_mb=2048 -malloc_limit_mb=256 -timeout=5 -max_len=4096 corpus >fuzz.log 2>&1
status=$?
set -e
# libjpeg and libpng print a line per corrupt image they refuse: only libFuzzer's lines here.
grep -E "^#[0-9]+ +(INITED|DONE)|^stat::|ERROR|SUMMARY|Test unit|crash-|oom-|timeout-" fuzz.log ||
  true
echo "[fuzz] exit $status; corpus now $(ls corpus | wc -l) inputs; log $out/fuzz.log"
exit "$status"
