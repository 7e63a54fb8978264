#!/usr/bin/env bash
# Tile bits and sampled values must not depend on the CPU: build the test kit's fingerprints
# binary with Debian's Rust (which ships the standard library's source, so `-Zbuild-std` builds
# std for any target) for wasm32-wasip1 (run by node's WASI), aarch64, armv7 and big-endian
# powerpc64 (run by qemu-user) and i686 (run natively through the cross loader, or by
# qemu-i386), and fail unless every target prints the fingerprints of the x86_64 host build
# and of the pinned table. Then build the no_std core library for wasm32-unknown-unknown and
# thumbv7em-none-eabihf. Installs what it needs from Debian when missing. Called by .ci/run;
# run alone with `bash .ci/cross.sh` (docs/checks.md, "Across targets").
set -euo pipefail
cd "$(dirname "$0")/.."
started=$(date +%s)

target_dir="${CARGO_TARGET_DIR:-$PWD/target}"
# Debian's compiler gets its own target directory: its artifacts and the stable toolchain's
# would otherwise invalidate each other.
cross_dir="$target_dir/cross"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

step() { printf '\n=== cross: %s ===\n' "$*"; }

step "system packages (Debian's Rust with std sources, lld, wasi-libc, qemu, cross gcc, node)"
# rust-web-llvm (rust-lld, the wasm linker) is only recommended by rustc-web.
packages=(rustc-web cargo-web rust-web-src rust-web-llvm lld-22 wasi-libc
  qemu-user qemu-system-arm
  gcc-aarch64-linux-gnu gcc-arm-linux-gnueabihf gcc-powerpc64-linux-gnu gcc-i686-linux-gnu
  libc6-dev-arm64-cross libc6-dev-armhf-cross libc6-dev-ppc64-cross libc6-dev-i386-cross)
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
command -v node >/dev/null 2>&1 || missing+=(nodejs)
if [ "${#missing[@]}" -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi
echo "$(/usr/bin/rustc --version), $(/usr/bin/cargo --version), node $(node --version), $(qemu-aarch64 --version | head -n 1)"

# Debian's cargo and rustc, never rustup's shims; flags from the environment would override
# the per-target ones below. The std library's own dependencies come from crates.io.
deb() {
  env -u RUSTFLAGS -u CARGO_ENCODED_RUSTFLAGS -u RUSTC_WRAPPER \
    PATH="/usr/bin:$PATH" RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 \
    CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc \
    CARGO_TARGET_ARMV7_UNKNOWN_LINUX_GNUEABIHF_LINKER=arm-linux-gnueabihf-gcc \
    CARGO_TARGET_POWERPC64_UNKNOWN_LINUX_GNU_LINKER=powerpc64-linux-gnu-gcc \
    CARGO_TARGET_I686_UNKNOWN_LINUX_GNU_LINKER=i686-linux-gnu-gcc \
    CARGO_TARGET_WASM32_WASIP1_RUSTFLAGS="$wasi_flags" \
    /usr/bin/cargo "$@" --locked --target-dir "$cross_dir"
}
# Rust's wasm32-wasip1 links its own copy of wasi-libc by default, which Debian does not ship:
# link Debian's wasi-libc instead, with its start file for a command (a `_start` that calls
# `main` and exits with its status). With `simd128` (which every current engine runs), so that
# the fills over points take the batched lanes there as on x86_64; armv7 (no NEON) runs the
# per-point path.
wasi_flags="-C link-self-contained=no -L /usr/lib/wasm32-wasi -C link-arg=/usr/lib/wasm32-wasi/crt1-command.o -C target-feature=+simd128"

targets=(wasm32-wasip1 aarch64-unknown-linux-gnu armv7-unknown-linux-gnueabihf
  powerpc64-unknown-linux-gnu i686-unknown-linux-gnu)

step "x86_64 host (stable toolchain, release) and the pinned table"
cargo run --quiet --release -p wavelet-noise-testkit --bin fingerprints >"$out/host"
cargo run --quiet --release -p wavelet-noise-testkit --bin fingerprints -- --pinned >"$out/pinned"
status=0
if ! diff -u --label pinned --label "x86_64 host" "$out/pinned" "$out/host"; then
  echo "cross: the x86_64 host build differs from the pinned table" >&2
  status=1
fi
lines=$(wc -l <"$out/pinned")
echo "x86_64 host: $(wc -l <"$out/host") fingerprints, pinned: $lines"

step "build the fingerprints for ${targets[*]} (Debian's rustc, -Zbuild-std, release, panic = abort)"
build_started=$(date +%s)
target_flags=()
for t in "${targets[@]}"; do target_flags+=(--target "$t"); done
# panic = abort and no std features (no backtrace symbolizer): less of std to compile, and
# neither changes an arithmetic instruction of the code under test.
deb build --release --config 'profile.release.panic="abort"' \
  -Zbuild-std=std,panic_abort -Zbuild-std-features= "${target_flags[@]}" \
  -p wavelet-noise-testkit --bin fingerprints
build_seconds=$(($(date +%s) - build_started))

# i686 binaries run on an x86_64 kernel with IA-32 emulation through the cross loader; without
# it, qemu-i386 runs them.
i686_loader=/usr/i686-linux-gnu/lib/ld-linux.so.2
if "$i686_loader" --help >/dev/null 2>&1; then
  i686_run=("$i686_loader" --library-path /usr/i686-linux-gnu/lib)
  i686_how="natively"
else
  i686_run=(qemu-i386 -L /usr/i686-linux-gnu)
  i686_how="qemu-i386"
fi

summary=()
for t in "${targets[@]}"; do
  bin="$cross_dir/$t/release/fingerprints"
  case "$t" in
    wasm32-wasip1) run=(node --no-warnings .ci/wasi-run.mjs "$bin.wasm") how="node WASI" ;;
    aarch64-*) run=(qemu-aarch64 -L /usr/aarch64-linux-gnu "$bin") how="qemu-aarch64" ;;
    armv7-*) run=(qemu-arm -L /usr/arm-linux-gnueabihf "$bin") how="qemu-arm" ;;
    powerpc64-*) run=(qemu-ppc64 -L /usr/powerpc64-linux-gnu "$bin") how="qemu-ppc64" ;;
    i686-*) run=("${i686_run[@]}" "$bin") how="$i686_how" ;;
  esac
  step "$t ($how)"
  run_started=$(date +%s%N)
  if ! "${run[@]}" >"$out/$t"; then
    echo "cross: $t: the fingerprints program failed" >&2
    summary+=("$t ($how): FAILED to run")
    status=1
    continue
  fi
  ms=$((($(date +%s%N) - run_started) / 1000000))
  cat "$out/$t"
  ok=1
  diff -u --label "x86_64 host" --label "$t" "$out/host" "$out/$t" || ok=0
  diff -u --label pinned --label "$t" "$out/pinned" "$out/$t" >/dev/null || ok=0
  if [ "$ok" -eq 1 ] && [ "$(wc -l <"$out/$t")" -eq "$lines" ] && [ "$lines" -gt 0 ]; then
    summary+=("$t ($how): fingerprints matched, $lines lines ($ms ms)")
  else
    summary+=("$t ($how): fingerprints DIFFER from the x86_64 host or the pinned table")
    status=1
  fi
done

step "no_std core library for wasm32-unknown-unknown and thumbv7em-none-eabihf (-Zbuild-std=core)"
deb build --release -Zbuild-std=core --target wasm32-unknown-unknown --target thumbv7em-none-eabihf \
  -p wavelet-noise --no-default-features
for t in wasm32-unknown-unknown thumbv7em-none-eabihf; do
  lib="$cross_dir/$t/release/libwavelet_noise.rlib"
  if [ -f "$lib" ]; then
    summary+=("$t: no_std core library built ($(wc -c <"$lib") bytes rlib)")
  else
    summary+=("$t: no_std core library MISSING")
    status=1
  fi
done

step "summary"
printf 'cross: %s\n' "${summary[@]}"
echo "cross: done in $(($(date +%s) - started)) s (the five fingerprint builds: $build_seconds s)"
exit "$status"
