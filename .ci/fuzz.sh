#!/usr/bin/env bash
# Fuzz every cargo-fuzz target in fuzz/ for a bounded time with AddressSanitizer; any crash,
# panic or failed check fails the script. Without a nightly toolchain (or cargo-fuzz), say so
# loudly and replay the committed corpora on stable instead (fuzz/tests/corpus.rs, built
# without libFuzzer).
#
# Usage, from the repository root: bash .ci/fuzz.sh
# FUZZ_SECONDS (default 60) sets the time per target.
set -euo pipefail

if [[ ! -f fuzz/Cargo.toml ]]; then
    echo "fuzz.sh: run me from the repository root (no fuzz/Cargo.toml in $(pwd))" >&2
    exit 2
fi
seconds="${FUZZ_SECONDS:-60}"

replay_only() {
    {
        echo "################################################################################"
        echo "## WARNING: $1"
        echo "## The fuzz targets are NOT run; only the committed corpora are replayed on stable."
        echo "################################################################################"
    } >&2
    cargo test -p wavelet-noise-fuzz --no-default-features
}

if ! cargo +nightly --version >/dev/null 2>&1; then
    replay_only "no nightly toolchain (cargo +nightly --version failed)"
    exit 0
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    echo "fuzz.sh: installing cargo-fuzz" >&2
    if ! cargo install cargo-fuzz --locked; then
        replay_only "cargo-fuzz is missing and could not be installed"
        exit 0
    fi
fi

# New corpus entries go to a scratch directory, so the committed corpora stay as they are.
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

cargo +nightly fuzz build --sanitizer address
for target in $(cargo +nightly fuzz list); do
    echo "fuzz.sh: $target for ${seconds}s" >&2
    mkdir -p "$work/$target"
    if ! cargo +nightly fuzz run --sanitizer address "$target" "$work/$target" "fuzz/corpus/$target" \
        -- -max_total_time="$seconds" -timeout=30 -print_final_stats=1; then
        echo "fuzz.sh: $target FAILED; the input is in fuzz/artifacts/$target/." >&2
        echo "fuzz.sh: reproduce with: cargo +nightly fuzz run $target fuzz/artifacts/$target/<file>" >&2
        exit 1
    fi
done
echo "fuzz.sh: every target ran ${seconds}s without a finding" >&2
