#!/usr/bin/env bash
# The viewer's benchmark (`caustics view --bench`: 1280x720, orbit, light motion, idle) under
# Xvfb, each run with an Xvfb of its own, in two set-ups:
#
#   default   the X server as Debian ships it;
#   tuned     the same server with glibc's malloc told to keep freed memory mapped.
#
# Presenting from lavapipe goes through the socket as one PutImage of the whole window per
# frame (3.7 MB at 1280x720; Mesa's software path uses no shared memory without DRI3, which
# Xvfb lacks). Xvfb allocates and frees a buffer that size for every frame, and with glibc's
# default thresholds it faults its pages in again each time. That is the X server's cost, not
# the viewer's, so both numbers are printed. Nothing is tuned in the viewer itself.
#
#   tools/bench-view.sh [--rounds N] [BINARY...] [-- VIEW OPTIONS...]
#
# BINARY defaults to build/caustics. On a shared machine one run says little: --rounds N runs
# every binary N times in each set-up, alternating (so a slow minute hits all of them), and
# then prints the median over the rounds of each binary's orbit, light and idle medians.
set -euo pipefail

cd "$(dirname "$0")/.."
rounds=1
binaries=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
    case $1 in
    --rounds)
        [ $# -ge 2 ] && [[ $2 =~ ^[1-9][0-9]{0,2}$ ]] ||
            { echo "bench-view: --rounds takes a count from 1 to 999" >&2; exit 2; }
        rounds=$2
        shift 2
        ;;
    *)
        binaries+=("$1")
        shift
        ;;
    esac
done
[ "${1:-}" = "--" ] && shift
[ ${#binaries[@]} -gt 0 ] || binaries=(build/caustics)
for binary in "${binaries[@]}"; do
    [ -x "$binary" ] || { echo "bench-view: no $binary (build first: tools/setup.sh render)" >&2; exit 2; }
done
command -v Xvfb >/dev/null || { echo "bench-view: Xvfb is not installed (apt-get install xvfb)" >&2; exit 2; }

tuned='glibc.malloc.trim_threshold=1073741824:glibc.malloc.mmap_threshold=268435456'
results=$(mktemp)
trap 'rm -f "$results"' EXIT

run_once() { # label, GLIBC_TUNABLES for the server, binary, view options...
    local label=$1 tunables=$2 binary=$3 display server
    shift 3
    for display in $(seq 90 140); do
        [ -e "/tmp/.X11-unix/X$display" ] || [ -e "/tmp/.X$display-lock" ] || break
    done
    GLIBC_TUNABLES=$tunables Xvfb ":$display" -screen 0 1920x1080x24 -nolisten tcp \
        >/dev/null 2>&1 &
    server=$!
    for _ in $(seq 50); do
        [ -e "/tmp/.X11-unix/X$display" ] && break
        sleep 0.1
    done
    local out rc=0
    out=$(DISPLAY=":$display" "$binary" view --bench "$@") || rc=$?
    kill "$server" 2>/dev/null || true
    wait "$server" 2>/dev/null || true
    [ $rc -eq 0 ] || { echo "bench-view: the $label run of $binary failed (exit $rc)" >&2; exit $rc; }
    local line
    line=$(printf '%s\n' "$out" | grep '^{' | tail -1)
    [ ${#binaries[@]} -eq 1 ] && printf '%-8s %s\n' "$label" "$line" ||
        printf '%-8s %s %s\n' "$label" "$binary" "$line"
    printf '%s\t%s\t%s\n' "$label" "$binary" "$line" >>"$results"
}

for _ in $(seq "$rounds"); do
    for binary in "${binaries[@]}"; do run_once default "" "$binary" "$@"; done
    for binary in "${binaries[@]}"; do run_once tuned "$tuned" "$binary" "$@"; done
done

if [ "$rounds" -gt 1 ] || [ ${#binaries[@]} -gt 1 ]; then
    python3 - "$results" "$rounds" <<'EOF'
import json, statistics, sys

runs = {}
for line in open(sys.argv[1]):
    label, binary, js = line.rstrip("\n").split("\t", 2)
    runs.setdefault((label, binary), []).append(json.loads(js))
print(f"\nmedian over {sys.argv[2]} round(s), ms:")
print("(cpu: this process's CPU time per frame, all threads; - where a binary does not report it)")
keys = ("orbit_median_ms", "light_median_ms", "idle_median_ms", "orbit_cpu_median_ms",
        "light_cpu_median_ms")
print(f"{'server':8} {'orbit':>7} {'light':>7} {'idle':>7} {'cpu orb':>7} {'cpu lgt':>7}  binary")
for (label, binary), rs in runs.items():
    m = [statistics.median(r[k] for r in rs) if all(k in r for r in rs) else None for k in keys]
    cells = " ".join(f"{v:7.2f}" if v is not None else f"{'-':>7}" for v in m)
    print(f"{label:8} {cells}  {binary}")
EOF
fi
