#!/usr/bin/env bash
# Checks the C API end to end: formatting, lints and Rust tests of capi/ (error codes, bit
# equality with the core, the committed header equal to cbindgen's output), then builds the
# static library in release, writes the expected values from the Rust core, compiles
# tests/c/test_capi.c with the system cc against the library and runs it, then does the same
# for the examples in docs/capi.md and compiles the header as C++.
# Run from anywhere: `bash capi/run-c-test.sh`.
set -euo pipefail
cd "$(dirname "$0")"

step() { printf '\n=== capi: %s ===\n' "$*"; }
target="${CARGO_TARGET_DIR:-../target}"
out="$target/c-test"
mkdir -p "$out"

# .ci/run sets WN_CAPI_LINTED=1: its format and workspace clippy steps have covered this crate.
if [ "${WN_CAPI_LINTED:-0}" != 1 ]; then
  step "format"
  cargo fmt --all -- --check

  step "clippy (all targets)"
  cargo clippy --all-targets -- -D warnings
fi

step "Rust tests (error codes, equality with the core, header up to date)"
cargo test

step "docs (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps

step "static library (release)"
cargo build --release --lib
lib="$target/release/libwavelet_noise_capi.a"
ls -l "$lib"

step "expected values, computed by the Rust core"
# The build `cargo test` left (the test profile): the values are the core's bits in any profile.
cargo run --profile test --example expected -- "$out/wn_expected.h"

step "C test: cc -std=c99 -Wall -Wextra -Werror -pedantic"
cc --version | head -n 1
cc -std=c99 -Wall -Wextra -Werror -pedantic -Iinclude -I"$out" tests/c/test_capi.c "$lib" \
  -lm -lpthread -ldl -o "$out/test_capi"
"$out/test_capi"

step "the examples in docs/capi.md"
awk -v out="$out" '/^```c$/ { n++; file = out "/docs_example_" n ".c"; printf "" > file; next }
  /^```$/ { file = ""; next } file != "" { print > file }' ../docs/capi.md
examples=("$out"/docs_example_*.c)
test "${#examples[@]}" -ge 2
for example in "${examples[@]}"; do
  test -s "$example"
  cc -std=c99 -Wall -Wextra -Werror -pedantic -Iinclude "$example" "$lib" \
    -lm -lpthread -ldl -o "${example%.c}"
  "${example%.c}"
done

if command -v c++ >/dev/null 2>&1; then
  step "header compiles as C++ too"
  printf '#include "wavelet_noise.h"\nint main() { return wn_status_message(WN_OK) == nullptr; }\n' \
    >"$out/header.cpp"
  c++ -std=c++11 -Wall -Wextra -Werror -Iinclude -c "$out/header.cpp" -o "$out/header.o"
fi
