#!/usr/bin/env bash
# The viewer's benchmark (`caustics view --bench`: 1280x720, orbit, light motion, idle) under
# Xvfb, run twice, each time with an Xvfb of its own:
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
#   tools/bench-view.sh [BINARY] [-- VIEW OPTIONS...]   (default binary: build/caustics)
set -euo pipefail

cd "$(dirname "$0")/.."
binary=build/caustics
if [ $# -gt 0 ] && [ "$1" != "--" ]; then
    binary=$1
    shift
fi
[ "${1:-}" = "--" ] && shift
[ -x "$binary" ] || { echo "bench-view: no $binary (build first: tools/setup.sh render)" >&2; exit 2; }
command -v Xvfb >/dev/null || { echo "bench-view: Xvfb is not installed (apt-get install xvfb)" >&2; exit 2; }

tuned='glibc.malloc.trim_threshold=1073741824:glibc.malloc.mmap_threshold=268435456'

run_once() { # label, GLIBC_TUNABLES for the server, view options...
    local label=$1 tunables=$2 display server
    shift 2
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
    [ $rc -eq 0 ] || { echo "bench-view: the $label run failed (exit $rc)" >&2; exit $rc; }
    printf '%-8s %s\n' "$label" "$(printf '%s\n' "$out" | grep '^{' | tail -1)"
}

run_once default "" "$@"
run_once tuned "$tuned" "$@"
