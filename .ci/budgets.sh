#!/usr/bin/env bash
# Budgets (docs/checks.md, "Budgets"): the stack each evaluation and construction entry point
# uses, and the `.text` of a minimal no_std program that generates a 16^3 tile and samples it.
# Fails when a measurement exceeds its bound. The bounds hold for the toolchain CI runs (Rust
# 1.95, x86_64-unknown-linux-gnu); another compiler may lay the code out differently.
#
# Usage, from the repository root: bash .ci/budgets.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"

# Bound on the `.text` of checks/no_std/src/bin/minimal.rs, in bytes: 25754 measured (25290
# since), +25 %,
# rounded up to a KiB.
text_bound=32768

# Stack: every wrapper of checks/no_panic, on a painted thread stack, against the bounds in
# checks/no_panic/src/stack.rs (the binary exits 1 when one is exceeded). The proven build
# itself, with the measuring calls added: every argument goes through `black_box`.
cargo build -p wavelet-noise-no-panic-check --profile no-panic --features stack
"$CARGO_TARGET_DIR/no-panic/wavelet-noise-no-panic-check" stack

# .text: the whole `.text` section of the linked host executable, as `size -A` reports it:
# the crate's code reachable from `main` (tile generation, sampling, the variance), the parts
# of core, libm and compiler_builtins it calls (including the formatting behind the panic
# messages of any panic path left), and the C runtime's start-up code, whose share is the
# `.text` of the same program without the crate (bin `empty`). `.rodata` is not counted.
cargo build -p wavelet-noise-no-std-check --profile no-std --bins
minimal="$CARGO_TARGET_DIR/no-std/wavelet-noise-no-std-minimal"
empty="$CARGO_TARGET_DIR/no-std/wavelet-noise-no-std-empty"
"$minimal" || { echo "budgets.sh: the minimal no_std program failed (exit $?)" >&2; exit 1; }
text_of() { size -A "$1" | awk '$1 == ".text" { print $2 }'; }
text=$(text_of "$minimal")
base=$(text_of "$empty")
if [[ -z "$text" || -z "$base" ]]; then
    echo "budgets.sh: no .text section found by size -A" >&2
    exit 1
fi
echo "no_std 16^3 generate + sample: .text $text bytes (bound $text_bound; C runtime start-up $base of them)"
if (( text > text_bound )); then
    echo "budgets.sh: .text $text bytes exceeds its bound of $text_bound" >&2
    exit 1
fi
echo "budgets.sh: every budget holds"
