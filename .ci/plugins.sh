#!/usr/bin/env bash
# Engine-plugin checks of the C ABI (docs/capi.md: "Shared library", "Unity and C#", "CMake and
# pkg-config"): the shared library exports exactly the header's functions under a versioned
# soname and passes the C test; later steps add the C# binding under Mono and the CMake package.
# Installs what it needs from Debian when missing. Run from anywhere: `bash .ci/plugins.sh`.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n=== plugins: %s ===\n' "$*"; }
started=$(date +%s)
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
release="$CARGO_TARGET_DIR/release"
out="$CARGO_TARGET_DIR/plugins"
rm -rf "$out"
mkdir -p "$out"

step "shared library: exactly the header's wn_* functions exported, versioned soname"
# With the example, so that this is the build capi/run-c-test.sh left (nothing to redo).
cargo build --release -p wavelet-noise-capi --lib --example expected
so="$release/libwavelet_noise_capi.so"
nm -D --defined-only "$so" | awk '{ print $3 }' | sort >"$out/exported.txt"
grep -o '\bwn_[a-z0-9_]*(' capi/include/wavelet_noise.h | tr -d '(' | sort -u >"$out/declared.txt"
test -s "$out/declared.txt"
diff "$out/declared.txt" "$out/exported.txt"
echo "exported: $(wc -l <"$out/exported.txt") symbols, the header declares the same"
soname=$(objdump -p "$so" | awk '$1 == "SONAME" { print $2 }')
echo "soname: $soname"
[[ "$soname" =~ ^libwavelet_noise_capi\.so\.[0-9]+$ ]]

step "the C test linked against the shared library"
cargo run --release -p wavelet-noise-capi --example expected -- "$out/wn_expected.h"
# The loader looks the library up by its soname: the file under that name, and the link name.
mkdir -p "$out/lib"
cp "$so" "$out/lib/$soname"
ln -s "$soname" "$out/lib/libwavelet_noise_capi.so"
cc -std=c99 -Wall -Wextra -Werror -pedantic -Icapi/include -I"$out" capi/tests/c/test_capi.c \
  -L"$out/lib" -lwavelet_noise_capi -lm -Wl,-rpath,"$out/lib" -o "$out/test_capi_shared"
# The program records the soname, not the unversioned link name.
objdump -p "$out/test_capi_shared" | grep -q "NEEDED *$soname\$"
"$out/test_capi_shared"

step "done in $(( $(date +%s) - started )) s"
