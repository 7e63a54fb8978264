#!/usr/bin/env bash
# The GPU checks, called by .ci/run: the WGSL evaluator run as compute shaders on a
# Vulkan implementation through wgpu against the CPU (gpu/tests/gpu.rs, gradient.rs,
# aperiodic.rs), its naga validation, the GLSL and HLSL ports up to date with it, and the GLSL
# compiled by glslangValidator for OpenGL and for Vulkan (SPIR-V). Installs Mesa's software
# Vulkan driver (lavapipe) and glslang-tools with apt-get when they are missing, and fails if
# the GPU test found no adapter.
# Run from anywhere: `bash .ci/gpu.sh`.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n=== gpu: %s ===\n' "$*"; }
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
# The Vulkan loader warns without a runtime directory; any private directory silences it.
XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
export XDG_RUNTIME_DIR

step "system packages (Mesa's Vulkan driver, glslang)"
missing=()
ls /usr/share/vulkan/icd.d/lvp_icd*.json >/dev/null 2>&1 || missing+=(mesa-vulkan-drivers)
command -v glslangValidator >/dev/null 2>&1 || missing+=(glslang-tools)
if [ "${#missing[@]}" -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi
echo "installed: lavapipe $(ls /usr/share/vulkan/icd.d/lvp_icd*.json), $(glslangValidator --version | head -n 1)"

step "format and clippy"
cargo fmt -p wavelet-noise-gpu -- --check
cargo clippy --manifest-path gpu/Cargo.toml --all-targets -- -D warnings

step "tests: naga validation, the ports up to date, every function on the GPU against the CPU"
log="$(mktemp)"
cargo test --release --manifest-path gpu/Cargo.toml -- --nocapture 2>&1 | tee "$log"
if grep -q '^SKIP' "$log"; then
  echo "error: the GPU test skipped (no adapter); CI must run it" >&2
  exit 1
fi
grep -q '^gpu: adapter ' "$log"

step "glslangValidator: the GLSL port for OpenGL, and for Vulkan as SPIR-V"
glslangValidator -S frag glsl/wavelet_noise.glsl
spirv="$(mktemp --suffix=.spv)"
glslangValidator -V -S frag glsl/wavelet_noise.glsl -o "$spirv"
test -s "$spirv"
