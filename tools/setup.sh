#!/usr/bin/env bash
# One-command set-up for a fresh Debian 12 machine.
#
#   tools/setup.sh render   install what is missing, build, render the default gem to brilliant.png
#   tools/setup.sh test     install what is missing, build, run the whole test suite
#   tools/setup.sh deps     only install what is missing
#
# Idempotent: packages already installed are not touched, and `apt-get update` runs only when
# something is missing. Builds go to build/ (the program is build/caustics), build-sanitize/
# (the unit tests under AddressSanitizer and UndefinedBehaviorSanitizer) and build-fuzz/ (the
# libFuzzer targets, clang, run for a fixed time).
set -euo pipefail

cd "$(dirname "$0")/.."

packages=(
    # build
    gcc g++ pkg-config meson ninja-build glslang-tools
    libvulkan-dev libglfw3-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libpng-dev
    libx11-dev libxrandr-dev # glfw3native.h, for the viewer's X11 connection
    # run: the lavapipe CPU Vulkan device and the validation layer
    mesa-vulkan-drivers vulkan-validationlayers libvulkan1
    # test: the libFuzzer runtime comes with clang's compiler-rt
    python3 xvfb xauth clang libclang-rt-14-dev
)

install_missing() {
    local missing=()
    for p in "${packages[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    local sudo=()
    [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    echo "setup: installing ${missing[*]}" >&2
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        "${missing[@]}" >/dev/null
}

configure() { # dir, extra meson options...
    local dir=$1
    shift
    if [ -f "$dir/build.ninja" ]; then
        meson setup --reconfigure "$dir" "$@" >/dev/null
    else
        meson setup "$dir" "$@" >/dev/null
    fi
}

build_main() {
    configure build -Dwerror=true
    meson compile -C build
}

# Prints the plain summary line "N passed, M failed" for the test runs of this script.
summary() {
    python3 - "$@" <<'PY'
import json, sys
passed = failed = skipped = 0
for log in sys.argv[1:]:
    for line in open(log):
        r = json.loads(line).get("result")
        if r in ("OK", "EXPECTEDFAIL"): passed += 1
        elif r == "SKIP": skipped += 1
        else: failed += 1
print(f"{passed} passed, {failed} failed" + (f", {skipped} skipped" if skipped else ""))
PY
}

run_tests() {
    local rc=0
    build_main
    meson test -C build --print-errorlogs --num-processes 2 || rc=1
    configure build-sanitize -Dwerror=true -Db_sanitize=address,undefined -Db_lundef=false \
        -Db_lto=false -Dviewer=auto # the viewer's unit test (its worker thread) runs here too
    meson compile -C build-sanitize
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
        meson test -C build-sanitize --suite unit --print-errorlogs --num-processes 2 || rc=1
    CC=clang CXX=clang++ configure build-fuzz -Dfuzz=true -Db_sanitize=address,undefined \
        -Db_lundef=false -Db_lto=false -Dviewer=disabled
    meson compile -C build-fuzz tests/fuzz/fuzz_gltf
    meson test -C build-fuzz --no-rebuild --suite fuzz --print-errorlogs || rc=1
    summary build/meson-logs/testlog.json build-sanitize/meson-logs/testlog.json \
        build-fuzz/meson-logs/testlog.json
    return $rc
}

case "${1:-}" in
    deps) install_missing ;;
    render)
        install_missing
        build_main
        # The caustic alone: in full sun it is a fraction of a per cent of the direct light.
        build/caustics render --direct off -o brilliant.png --stats brilliant.json
        echo "setup: wrote brilliant.png (stats in brilliant.json)"
        ;;
    test)
        install_missing
        run_tests
        ;;
    *)
        echo "usage: tools/setup.sh render|test|deps" >&2
        exit 2
        ;;
esac
