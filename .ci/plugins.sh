#!/usr/bin/env bash
# Engine-plugin checks of the C ABI (docs/capi.md: "Shared library", "Unity and C#", "CMake and
# pkg-config"): the shared library exports exactly the header's functions under a versioned
# soname and passes the C test; the C# binding (capi/bindings/csharp), compiled with Mono's mcs,
# passes its test under mono; capi/install.sh installs the CMake package and the pkg-config file
# into a prefix, and a C program builds against both (static and shared). Installs what it needs
# from Debian (mono-mcs, mono-runtime, cmake, pkgconf) when missing. Run from anywhere:
# `bash .ci/plugins.sh`.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n=== plugins: %s ===\n' "$*"; }
started=$(date +%s)
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
release="$CARGO_TARGET_DIR/release"
out="$CARGO_TARGET_DIR/plugins"
rm -rf "$out"
mkdir -p "$out"

# command -> Debian package, installed in one apt run when any is missing.
declare -A packages=([mcs]=mono-mcs [mono]=mono-runtime [cmake]=cmake [pkg-config]=pkgconf)
missing=()
for command in "${!packages[@]}"; do
  command -v "$command" >/dev/null 2>&1 || missing+=("${packages[$command]}")
done
if [ "${#missing[@]}" -gt 0 ]; then
  step "apt-get install ${missing[*]}"
  apt_started=$(date +%s)
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  echo "installed in $(( $(date +%s) - apt_started )) s"
fi

step "shared library: exactly the header's wn_* functions exported, versioned soname"
# The build capi/run-c-test.sh left (nothing to redo).
cargo build --release -p wavelet-noise-capi --lib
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
cs="$out/csharp"
mkdir -p "$cs"
# The test-profile build of the C ABI step: the values are the core's bits in any profile.
cargo run --profile test -p wavelet-noise-capi --example expected -- "$out/wn_expected.h" "$cs/WnExpected.cs"
# The loader looks the library up by its soname: the file under that name, and the link name.
mkdir -p "$out/lib"
cp "$so" "$out/lib/$soname"
ln -s "$soname" "$out/lib/libwavelet_noise_capi.so"
cc -std=c99 -Wall -Wextra -Werror -pedantic -Icapi/include -I"$out" capi/tests/c/test_capi.c \
  -L"$out/lib" -lwavelet_noise_capi -lm -Wl,-rpath,"$out/lib" -o "$out/test_capi_shared"
# The program records the soname, not the unversioned link name.
needed=$(objdump -p "$out/test_capi_shared")
grep -q "NEEDED *$soname\$" <<<"$needed"
"$out/test_capi_shared"

step "C# binding: compiled with mcs, run with mono against the golden table"
mcs --version
# As in a Unity project: the binding as source, the native library next to the assembly.
cp "$so" "$cs/libwavelet_noise_capi.so"
sources=(capi/bindings/csharp/WaveletNoise.cs capi/bindings/csharp/tests/TestWaveletNoise.cs "$cs/WnExpected.cs")
mcs -warnaserror+ -out:"$cs/test.exe" "${sources[@]}"
mono "$cs/test.exe"
# Runtimes without System.Span (Unity before 2021.2): the array overloads alone.
mcs -warnaserror+ -define:WAVELET_NOISE_NO_SPAN -out:"$cs/test_no_span.exe" "${sources[@]}"
mono "$cs/test_no_span.exe"
# The C# example of docs/capi.md.
awk '/^```csharp$/ { on = 1; next } /^```$/ { on = 0 } on' docs/capi.md >"$cs/docs_example.cs"
test -s "$cs/docs_example.cs"
mcs -warnaserror+ -out:"$cs/docs_example.exe" capi/bindings/csharp/WaveletNoise.cs "$cs/docs_example.cs"
mono "$cs/docs_example.exe"
# The iOS / WebGL player build (IL2CPP, DllImport("__Internal")) compiles too.
mcs -warnaserror+ -target:library -define:UNITY_IOS -out:"$cs/ios.dll" capi/bindings/csharp/WaveletNoise.cs

step "CMake package and pkg-config file: capi/install.sh, then a C program built against them"
prefix="$out/prefix"
bash capi/install.sh "$prefix"
# The pinned hash of the tile the program generates (16^3, seed 0: WN_GOLDEN_TILES[0]).
pinned=$(grep -A1 'WN_GOLDEN_TILES\[\]' "$out/wn_expected.h" | grep -o '0x[0-9a-f]\{16\}')
test -n "$pinned"
cmake --version | head -n 1
cmake -S capi/examples/cmake -B "$out/cmake" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release
cmake --build "$out/cmake"
"$out/cmake/example_shared" "$pinned"
"$out/cmake/example_static" "$pinned"
# (ldd's output read whole first: grep -q leaving early must not fail the pipe.)
loads() { local libs; libs=$(ldd "$1"); grep -q "$2" <<<"$libs"; }
loads "$out/cmake/example_shared" "$soname => $prefix/lib/$soname"
if loads "$out/cmake/example_static" wavelet_noise; then
  echo "example_static loads the shared library" >&2
  exit 1
fi
# The version file refuses an incompatible request.
if cmake -S capi/examples/cmake -B "$out/cmake-0.2" -DCMAKE_PREFIX_PATH="$prefix" \
  -DWAVELET_NOISE_VERSION=0.2 >"$out/cmake-0.2.log" 2>&1; then
  echo "find_package(wavelet_noise 0.2) accepted version 0.1" >&2
  exit 1
fi
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
echo "pkg-config: wavelet_noise $(pkg-config --modversion wavelet_noise): $(pkg-config --cflags --libs wavelet_noise)"
cc -std=c99 -Wall -Wextra -Werror -pedantic capi/examples/cmake/main.c \
  $(pkg-config --cflags --libs wavelet_noise) -Wl,-rpath,"$(pkg-config --variable=libdir wavelet_noise)" \
  -o "$out/example_pkg_config"
"$out/example_pkg_config" "$pinned"
loads "$out/example_pkg_config" "$soname => $prefix/lib/$soname"

step "done in $(( $(date +%s) - started )) s"
