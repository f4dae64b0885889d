#!/bin/sh
# Runs a libFuzzer target for a fixed time over the checked-in seeds; any crash, leak,
# sanitizer report or timeout fails the test and leaves the input in WORKDIR.
# usage: run_fuzz.sh FUZZER WORKDIR SECONDS SEED_DIR...
set -eu
fuzzer=$1 work=$2 seconds=$3
shift 3
mkdir -p "$work/corpus"
exec "$fuzzer" "$work/corpus" "$@" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 \
    -max_len=65536 -artifact_prefix="$work/" -print_final_stats=1
