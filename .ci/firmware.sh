#!/usr/bin/env bash
# The Cortex-M4F firmware (embedded/, docs/embedded.md): builds it for thumbv7em-none-eabihf
# with Debian's Rust and `-Zbuild-std=core`, runs it on qemu-system-arm's MPS2-AN386 board with
# semihosting and `-icount shift=0` (one instruction per virtual nanosecond), and fails when
# - the firmware fails a check (tile hash, pinned values, flash table, its own calibrations),
# - an entry point's instructions per call or stack bytes exceed the budgets below,
# - `.text` or `.rodata` of the image exceed theirs,
# - the soft-double proof (tools/soft_double.py) finds software double arithmetic in an f32
#   entry point that is not on its PENDING list.
# It installs what it needs with apt when missing.
#
# Usage, from the repository root: bash .ci/firmware.sh
# With WN_PRINT_BUDGETS=1 it also prints the budget table and section bounds that the rule
# below gives for this run's figures, ready to replace the ones here (after a change that makes
# the firmware faster or smaller).
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
started=$(date +%s)

# The budgets: the figures measured on this firmware plus 25 % (instructions rounded up to
# 10, stack as .ci/budgets.sh: at least 128 bytes of margin, rounded up to 64 bytes). Per call,
# or per point for the fills and sample_points, per coefficient for generate and
# from_coefficients. When a change moves a figure, measure again (`WN_PRINT_BUDGETS=1` prints
# every figure and this table) and set these from that run.
#   name                         instructions   stack
budgets='
    generate_16                        13300   5760
    sample                               320   320
    sample_with_gradient                 430   448
    multiband                           2860   640
    footprint_width                     2980   640
    footprint_anisotropic               6420   1088
    curl                                1830   512
    curl_footprint                      7270   960
    sample_projected                   18460   3776
    multiband_projected                57030   4224
    multiband_with_gradient              3480   832
    footprint_with_gradient              7130   1152
    multiband_projected_with_gradient  238340   4352
    fill_footprint_on_surface_with_gradient 240630   4992
    fill_plain                           610   2176
    fill_projected                     17930   4096
    fill_multiband                      2840   1536
    fill_multiband_projected           57020   5056
    fill_footprint                      2990   1536
    fill_footprint_on_surface          57190   5056
    sample_points                        610   1664
    to_uniform                          7420   448
    threshold_for_coverage              5080   448
    inverse_normal_cdf                  5230   448
    normal_cdf                          6840   384
    retained_std_dev                    4480   512
    f64_sample                          2940   448
    f64_multiband                      29880   1088
    f64_footprint_width                34820   1472
    f64_curl                           12920   576
    f64_sample_projected               21730   3840
    f64_multiband_projected            84160   4352
    generate_8                         15040   4480
    generate_32                        12690   7808
    from_coefficients_8                 4240   3200
    from_coefficients_16                2420   3648
    from_coefficients_32                1830   4544
'
# Bounds on the image's sections, bytes (measured + 25 %, rounded up to a KiB).
text_bound=287744
rodata_bound=33792

# The speed targets for the f32 paths (instructions, as a multiple of one `sample` or per
# coefficient): reported, not enforced, because they are not met yet (docs/embedded.md).
#   name               at most
targets='
    multiband          5
    footprint_width    6
    sample_projected   20
'
generate_target=10000

# --- tools --------------------------------------------------------------------------------
missing=()
for pkg in rustc-web cargo-web rust-web-src rust-web-llvm lld-22 llvm-22 qemu-system-arm; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if ((${#missing[@]})); then
    echo "firmware.sh: installing ${missing[*]}"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi

# --- build --------------------------------------------------------------------------------
target=thumbv7em-none-eabihf
PATH=/usr/bin:$PATH RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 /usr/bin/cargo build --quiet \
    -p wavelet-noise-firmware --profile firmware --target "$target" -Zbuild-std=core
elf="$CARGO_TARGET_DIR/$target/firmware/wavelet-noise-firmware"
built=$(date +%s)

# --- run ----------------------------------------------------------------------------------
out=$(mktemp)
trap 'rm -f "$out"' EXIT
status=0
timeout 600 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic -monitor none \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf" </dev/null >"$out" 2>&1 || status=$?
cat "$out"
ran=$(date +%s)
if ((status != 0)); then
    echo "firmware.sh: the firmware exited with status $status (1 wrong bits, 2 calibration, 3 fault, 124 timeout)" >&2
    exit 1
fi

# --- budgets ------------------------------------------------------------------------------
fail=0
echo
echo "instructions per call (per point for fills, per coefficient for generate/from_coefficients) and stack bytes"
printf '  %-28s %12s %10s %8s %8s\n' entry instructions bound stack bound
while read -r name instructions stack; do
    [[ -z "$name" ]] && continue
    got=$(awk -v n="$name" '$1 == "entry" && $2 == n { print $3, $4 }' "$out")
    if [[ -z "$got" ]]; then
        echo "firmware.sh: no measurement for $name" >&2
        fail=1
        continue
    fi
    read -r gi gs <<<"$got"
    flag=""
    if ((gi > instructions)); then flag+=" INSTRUCTIONS OVER"; fail=1; fi
    if ((gs > stack)); then flag+=" STACK OVER"; fail=1; fi
    printf '  %-28s %12d %10d %8d %8d%s\n' "$name" "$gi" "$instructions" "$gs" "$stack" "$flag"
done <<<"$budgets"
for name in $(awk '$1 == "entry" { print $2 }' "$out"); do
    if ! awk -v n="$name" '$1 == n { found = 1 } END { exit !found }' <<<"$budgets"; then
        echo "firmware.sh: $name is measured but has no budget" >&2
        fail=1
    fi
done

sample=$(awk '$1 == "entry" && $2 == "sample" { print $3 }' "$out")
while read -r name most; do
    [[ -z "$name" ]] && continue
    got=$(awk -v n="$name" '$1 == "entry" && $2 == n { print $3 }' "$out")
    awk -v n="$name" -v g="$got" -v s="$sample" -v m="$most" 'BEGIN {
        printf "  target: %s at most %d x sample: %.1f x (%s)\n", n, m, g / s, g <= m * s ? "met" : "not met" }'
done <<<"$targets"
gen=$(awk '$1 == "entry" && $2 == "generate_16" { print $3 }' "$out")
echo "  target: generate 16^3 at most $generate_target per coefficient: $gen ($( ((gen <= generate_target)) && echo met || echo "not met"))"

size_of() { llvm-size-22 -A "$elf" | awk -v s="$1" '$1 == s { print $2 }'; }
text=$(size_of .text)
rodata=$(size_of .rodata)
echo "sections: .text $text (bound $text_bound), .rodata $rodata (bound $rodata_bound), .data $(size_of .data), .bss $(size_of .bss) bytes"
if ((text > text_bound)); then echo "firmware.sh: .text $text exceeds $text_bound" >&2; fail=1; fi
if ((rodata > rodata_bound)); then echo "firmware.sh: .rodata $rodata exceeds $rodata_bound" >&2; fail=1; fi

if [[ "${WN_PRINT_BUDGETS:-}" == 1 ]]; then
    echo
    echo "budgets for this run's figures (the rule above):"
    awk '$1 == "entry" {
        i = $3; s = $4; m = int(s / 4); if (m < 128) m = 128
        printf "    %-32s%8d   %d\n", $2, int((i * 1.25 + 9) / 10) * 10, int((s + m + 63) / 64) * 64 }' "$out"
    echo "text_bound=$(( (text * 5 / 4 + 1023) / 1024 * 1024 ))"
    echo "rodata_bound=$(( (rodata * 5 / 4 + 1023) / 1024 * 1024 ))"
fi

# --- soft double --------------------------------------------------------------------------
echo
python3 tools/soft_double.py "$elf" llvm-objdump-22 || fail=1

echo "firmware.sh: build $((built - started)) s, qemu run $((ran - built)) s, total $(( $(date +%s) - started )) s"
if ((fail)); then
    echo "firmware.sh: FAILED" >&2
    exit 1
fi
echo "firmware.sh: every check and budget holds"
