#!/usr/bin/env bash
# Tile bits and sampled values must not depend on the build: run the fingerprints binary of the test kit in
# debug, release, and release with `-C target-cpu=native` (FMA, AVX, ... available to the
# compiler), and fail unless all three print the same fingerprints. The native build uses its
# own target directory so that it does not invalidate the main one.
set -euo pipefail
cd "$(dirname "$0")/.."

target_dir="${CARGO_TARGET_DIR:-target}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

run() { cargo run --quiet -p wavelet-noise-testkit --bin fingerprints "$@"; }
run >"$out/debug"
run --release >"$out/release"
CARGO_TARGET_DIR="$target_dir/native" RUSTFLAGS="${RUSTFLAGS:-} -C target-cpu=native" \
    run --release >"$out/native"

status=0
for build in release native; do
    if ! diff -u "$out/debug" "$out/$build"; then
        echo "determinism: the $build build differs from the debug build" >&2
        status=1
    fi
done
if [ "$status" -eq 0 ]; then
    echo "determinism: $(wc -l <"$out/debug") fingerprints identical in debug, release and release + target-cpu=native"
fi
exit "$status"
