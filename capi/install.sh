#!/usr/bin/env bash
# Installs the C ABI into a prefix (docs/capi.md, "CMake and pkg-config"):
#   PREFIX/include/wavelet_noise.h
#   PREFIX/lib/libwavelet_noise_capi.a
#   PREFIX/lib/libwavelet_noise_capi.so.<ABI> (the soname) and the link name libwavelet_noise_capi.so
#   PREFIX/lib/cmake/wavelet_noise/wavelet_noiseConfig.cmake, wavelet_noiseConfigVersion.cmake
#   PREFIX/lib/pkgconfig/wavelet_noise.pc
# after building the release libraries. Linux (ELF) only. Usage: `bash capi/install.sh PREFIX`.
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 PREFIX" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$1"
prefix=$(cd "$1" && pwd)
release="${CARGO_TARGET_DIR:-$here/../target}/release"

(cd "$here" && cargo build --release --lib)

# One source for each value: the crate's version, build.rs's soname.
version=$(sed -n 's/^version = "\(.*\)"$/\1/p' "$here/Cargo.toml" | head -n 1)
soname=$(objdump -p "$release/libwavelet_noise_capi.so" | awk '$1 == "SONAME" { print $2 }')
[[ "$version" =~ ^([0-9]+)\.([0-9]+)\.[0-9]+ ]] || { echo "no version in Cargo.toml" >&2; exit 1; }
major=${BASH_REMATCH[1]}
minor=${BASH_REMATCH[2]}
[ -n "$soname" ] || { echo "the shared library has no soname" >&2; exit 1; }
sizeof_void_p=$(( $(getconf LONG_BIT) / 8 ))

mkdir -p "$prefix/include" "$prefix/lib/cmake/wavelet_noise" "$prefix/lib/pkgconfig"
install -m 644 "$here/include/wavelet_noise.h" "$prefix/include/"
install -m 644 "$release/libwavelet_noise_capi.a" "$prefix/lib/"
install -m 755 "$release/libwavelet_noise_capi.so" "$prefix/lib/$soname"
ln -sfn "$soname" "$prefix/lib/libwavelet_noise_capi.so"

fill() {
  sed -e "s|@PREFIX@|$prefix|g" -e "s|@VERSION@|$version|g" -e "s|@VERSION_MAJOR@|$major|g" \
    -e "s|@VERSION_MINOR@|$minor|g" -e "s|@SONAME@|$soname|g" \
    -e "s|@SIZEOF_VOID_P@|$sizeof_void_p|g" "$here/cmake/$1.in" >"$2"
}
fill wavelet_noiseConfig.cmake "$prefix/lib/cmake/wavelet_noise/wavelet_noiseConfig.cmake"
fill wavelet_noiseConfigVersion.cmake "$prefix/lib/cmake/wavelet_noise/wavelet_noiseConfigVersion.cmake"
fill wavelet_noise.pc "$prefix/lib/pkgconfig/wavelet_noise.pc"
echo "installed wavelet_noise $version ($soname) into $prefix"
