#!/usr/bin/env python3
# Usage: python3 tools/soft_double.py [--lines] ELF [OBJDUMP]
#   ELF: the firmware built for thumbv7em-none-eabihf (.ci/firmware.sh builds it);
#   OBJDUMP: an LLVM objdump that reads Thumb-2 (default llvm-objdump-22; the llvm-nm and
#   llvm-addr2line of the same name are used for the symbol table and the lines);
#   --lines: under each f32 wrapper that reaches soft double, the lines of the crate's src/
#   where its soft-double calls were inlined from (innermost line of the crate, from the debug
#   info), the most frequent first: where the f64 arithmetic to remove is.
"""The soft-double proof: does any f32 entry point reach software double arithmetic?

The Cortex-M4F's FPU has single precision only, so every `f64` operation of the f32 paths
becomes a call into compiler_builtins' soft-float routines (`__aeabi_dadd`, `__aeabi_dmul`,
`__aeabi_dcmp*`, `__aeabi_f2d`, `__aeabi_d2f`, ...). This reads the disassembly of the
firmware, builds its call graph from every direct branch (`bl`, `blx`, `b`, `b.w` and
conditional branches into another function: calls and tail calls alike), and for each wrapper
of embedded/src/calls.rs reports whether it reaches such a routine, and by which chain.

- `wn_*` wrappers (f32 points) must not reach one, unless listed in PENDING below;
- an indirect branch (`blx rN`, `bx rN` other than `bx lr`) reachable from a wrapper cannot be
  followed: it fails the proof of that wrapper like a soft-double call;
- `f64_*` wrappers (f64 points) are the positive control: they must reach soft double, or the
  check itself is broken (it would then prove nothing).

Exit status 1 when a wrapper not in PENDING reaches soft double, a control does not, or a
name in PENDING has no wrapper.
"""
import bisect, collections, re, subprocess, sys

# The wrappers that still reach f64 (reported, not failed). When a change removes the double
# arithmetic from one, the check says so: take it out of this list. What is left is not per
# point: the distribution functions (`to_uniform`, `threshold_for_coverage`, the normal CDF and
# its inverse, `retained_std_dev`) are f64 by design, for their quantile accuracy; a tile's
# construction adds its per-plane variance sums in f64, once per tile.
PENDING = [
    'wn_to_uniform',
    'wn_threshold_for_coverage',
    'wn_inverse_normal_cdf',
    'wn_normal_cdf',
    'wn_retained_std_dev',
    'wn_generate_8',
    'wn_generate_16',
    'wn_generate_32',
    'wn_from_coefficients_8',
    'wn_from_coefficients_16',
    'wn_from_coefficients_32',
]

# compiler_builtins' double-precision routines: the AEABI names (`__aeabi_dadd`, `__aeabi_cdcmpeq`,
# `__aeabi_f2d`, `__aeabi_i2d`, ...) and the generic ones (`__adddf3`, `__eqdf2`, `__floatsidf`,
# `__fixdfsi`, `__extendsfdf2`, `__truncdfsf2`, `__powidf2`).
SOFT_DOUBLE = re.compile(r'^__aeabi_(c?d\w+|[a-z]*2d)$|^__\w*df\w*$')

FUNC = re.compile(r'^([0-9a-f]+) <(.+)>:$')
INSN = re.compile(r'^\s*([0-9a-f]+):\s+((?:[0-9a-f]{4} )+)\s*(\S+)\s*(.*)$')
# lld fills the gaps between functions with 0xd4d4 halfwords, which decode as `bmi` backwards:
# padding, not code.
PADDING = 'd4d4'

COND = r'(?:eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?'
DIRECT = re.compile(r'^(?:bl|blx|b)' + COND + r'(?:\.w|\.n)?$')
BX = re.compile(r'^bx' + COND + r'(?:\.w|\.n)?$')
TARGET = re.compile(r'^(?:0x)?([0-9a-f]+)\b')


def disassemble(elf, objdump):
    out = subprocess.run([objdump, '-d', '-C', elf], capture_output=True, text=True,
                         check=True).stdout
    funcs = {}      # start address -> name
    insns = []      # (function start, address, mnemonic, operands)
    start = None
    for line in out.split('\n'):
        m = FUNC.match(line)
        if m:
            start = int(m.group(1), 16)
            funcs[start] = m.group(2)
            continue
        m = INSN.match(line)
        if m and start is not None and m.group(2).strip() != PADDING:
            insns.append((start, int(m.group(1), 16), m.group(3), m.group(4)))
    # Identical code folding gives one address several names (two wrappers with the same body):
    # objdump labels it with one, the symbol table has all.
    names = collections.defaultdict(set)
    nm = subprocess.run([objdump.replace('objdump', 'nm'), '-C', '--defined-only', elf],
                        capture_output=True, text=True, check=True).stdout
    for line in nm.split('\n'):
        parts = line.split(maxsplit=2)
        if len(parts) == 3 and parts[1] in 'tTwW':
            names[int(parts[0], 16) & ~1].add(parts[2])
    return funcs, insns, names


def graph(funcs, insns):
    starts = sorted(funcs)
    def owner(addr):
        i = bisect.bisect_right(starts, addr) - 1
        return starts[i] if i >= 0 else None
    calls = collections.defaultdict(set)      # caller start -> callee starts
    indirect = collections.defaultdict(list)  # caller start -> indirect branch addresses
    sites = []                                # (caller start, callee start) per branch site
    for start, addr, mnemonic, ops in insns:
        if DIRECT.match(mnemonic):
            t = TARGET.match(ops)
            if t is None:   # `blx r3`: a register operand
                indirect[start].append(addr)
                continue
            callee = owner(int(t.group(1), 16))
            if callee is not None and callee != start:
                calls[start].add(callee)
                sites.append((start, callee, addr))
        elif BX.match(mnemonic) and ops.split()[0] != 'lr':
            indirect[start].append(addr)
    return calls, indirect, sites


def reach(root, calls, funcs, soft):
    """The first soft-double routine reached from `root` (breadth first, shortest chain) and
    that chain, or None; and the functions reached."""
    seen = {root: None}
    queue = collections.deque([root])
    found = None
    while queue:
        f = queue.popleft()
        if f in soft and found is None:
            found = f
        for g in sorted(calls.get(f, ())):
            if g not in seen:
                seen[g] = f
                queue.append(g)
    chain = None
    if found is not None:
        chain = []
        f = found
        while f is not None:
            chain.append(funcs[f])
            f = seen[f]
        chain.reverse()
    return chain, seen


def short(name):
    # Demangled generic names are long: the path without its generic arguments.
    name = re.sub(r'<[^<>]*>', '', re.sub(r'<[^<>]*>', '', re.sub(r'<[^<>]*>', '', name)))
    name = name.strip(':')
    return name if len(name) <= 70 else name[:67] + '...'


def crate_lines(elf, objdump, addrs):
    """(line, count) of the innermost line of the crate's own src/ in the inline chain of each
    address, most frequent first."""
    if not addrs:
        return []
    out = subprocess.run([objdump.replace('objdump', 'addr2line'), '-i', '-a', '-e', elf]
                         + [hex(a) for a in addrs], capture_output=True, text=True,
                         check=True).stdout
    counts = collections.Counter()
    found = None
    for line in out.split('\n') + ['0x']:
        if line.startswith('0x'):
            if found is not None:
                counts[found] += 1
            found = '?'
        elif found == '?' and '/src/' in line and '/embedded/' not in line \
                and '/rustlib/' not in line and '/.cargo/' not in line:
            found = line[line.index('/src/') + 1:]
    return counts.most_common()


def main():
    args = sys.argv[1:]
    lines = '--lines' in args
    args = [a for a in args if a != '--lines']
    if not args:
        sys.exit(__doc__)
    elf = args[0]
    objdump = args[1] if len(args) > 1 else 'llvm-objdump-22'  # llvm-nm-22 etc. beside it
    funcs, insns, names = disassemble(elf, objdump)
    calls, indirect, sites = graph(funcs, insns)
    soft = {a for a, n in funcs.items()
            if SOFT_DOUBLE.match(n) or any(SOFT_DOUBLE.match(x) for x in names.get(a, ()))}
    if not soft:
        print('soft_double: no soft-double routine in the image at all')
    total = sum(1 for _, callee, _ in sites if callee in soft)
    outside = sum(1 for caller, callee, _ in sites if callee in soft and caller not in soft)
    print(f'soft_double: {len(soft)} soft-double routines in the image, called from {total} '
          f'branch sites ({outside} of them outside the soft-float routines)')
    by_name = {n: a for a, n in funcs.items()}
    for a, ns in names.items():
        if a in funcs:
            for n in ns:
                by_name.setdefault(n, a)
    wrappers = sorted(n for n in by_name if n.startswith('wn_') or n.startswith('f64_'))
    failed = False
    reached_by_f32 = set()
    for name in PENDING:
        if name not in by_name:
            print(f'soft_double: PENDING names {name}, which is not a wrapper in the image')
            failed = True
    clean, pending_hits, stale = [], [], []
    for name in wrappers:
        chain, seen = reach(by_name[name], calls, funcs, soft)
        blind = sorted(hex(a) for f in seen for a in indirect.get(f, ()))
        hit = [a for f, g, a in sites if g in soft and f in seen and f not in soft]
        hit_sites = len(hit)
        if name.startswith('wn_'):
            reached_by_f32 |= set(seen)
        if name.startswith('f64_'):
            status = 'control, reaches soft double' if chain else 'CONTROL FAILED: no soft double found'
            failed |= chain is None
        elif chain is None and not blind:
            status = 'clean' + (' (in PENDING: remove it)' if name in PENDING else '')
            clean.append(name)
            if name in PENDING:
                stale.append(name)
        elif name in PENDING:
            status = 'pending, reaches soft double' if chain else 'pending, indirect branches'
            pending_hits.append(name)
        else:
            status = 'FAILS: reaches soft double' if chain else 'FAILS: indirect branch at ' + ', '.join(blind)
            failed = True
        detail = f'{len(seen) - 1} functions reached'
        if chain:
            detail += f', {hit_sites} soft-double call sites; ' + ' -> '.join(short(c) for c in chain[1:])
        print(f'  {name:32} {status}: {detail}')
        if lines and chain and name.startswith('wn_'):
            for where, count in crate_lines(elf, objdump, hit)[:8]:
                print(f'      {count:5} x {where}')
    f32_sites = sum(1 for f, g, _ in sites if g in soft and f in reached_by_f32 and f not in soft)
    print(f'soft_double: {f32_sites} soft-double call sites in the code the f32 wrappers reach')
    print(f'soft_double: {len(clean)} f32 wrappers free of soft double, {len(pending_hits)} pending'
          + (f', {len(stale)} pending but clean (take them out of PENDING)' if stale else ''))
    sys.exit(1 if failed else 0)


if __name__ == '__main__':
    main()
