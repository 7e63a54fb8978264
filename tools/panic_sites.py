#!/usr/bin/env python3
# Usage: cargo build -p wavelet-noise-no-panic-check --profile no-panic --features probe and then
#   objdump -d -l -C --no-show-raw-insn $CARGO_TARGET_DIR/no-panic/wavelet-noise-no-panic-check > np.asm
#   python3 tools/panic_sites.py np.asm [$CARGO_TARGET_DIR/no-panic/wavelet-noise-no-panic-check]
# With the binary, each site is named by its innermost line in the crate's own sources and
# the chain of inlined calls that leads there (`addr2line -i`), which is where a fix goes;
# without it, by the last line objdump printed before the call (often a line of core).
"""Where can each no-panic wrapper panic? Reads `objdump -dlC` of the probe build and prints,
per wrapper, the panic calls reachable from it with the source line of each call site."""
import collections, os, re, sys
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) + '/'
asm = open(sys.argv[1]).read().split('\n')
calls = collections.defaultdict(set)   # func -> callees
sites = collections.defaultdict(set)   # func -> (loc, panic callee)
func = None; loc = '?'
PANIC = re.compile(r'core::panicking|panic_bounds_check|slice_(start|end)_index|slice_index_order_fail|slice_.*_fail|unwrap_failed|expect_failed|core::option::expect|panic_fmt|panic_const|assert_failed|core::result::unwrap')
for l in asm:
    m = re.match(r'^[0-9a-f]+ <(.*)>:$', l)
    if m: func = m.group(1); continue
    if l.startswith('/') and re.search(r':\d+', l): loc = l.strip().split(' ')[0]; continue
    m = re.search(r'\b(?:call|jmp)\s+[0-9a-f]+ <(.*)>', l) or re.search(r'\b(?:call|jmp)\s+\*.*# [0-9a-f]+ <(.*)>', l) or re.search(r'\bj[a-z]+\s+[0-9a-f]+ <(.*)>', l)
    if m and func:
        callee = re.sub(r'\+0x[0-9a-f]+$', '', m.group(1))
        if PANIC.search(callee):
            addr = l.split(':')[0].strip()
            sites[func].add((addr, loc.replace(ROOT, ''), callee.split('::')[-1][:40]))
        elif callee != func:
            calls[func].add(callee)
# Inline chains of every site, from one addr2line run: innermost crate line <- callers.
chains = {}
if len(sys.argv) > 2:
    import subprocess
    addrs = sorted({a for v in sites.values() for a, _, _ in v})
    out = subprocess.run(['addr2line', '-i', '-a', '-e', sys.argv[2]] + ['0x' + a for a in addrs],
                         capture_output=True, text=True).stdout.split('\n')
    cur = None
    for line in out:
        if line.startswith('0x'):
            cur = line[2:].lstrip('0') or '0'; chains[cur] = []
        elif cur is not None and line.startswith(ROOT) and 'checks/no_panic' not in line:
            chains[cur].append(line.replace(ROOT, '').split(' ')[0])
def site_name(addr, loc):
    chain = chains.get(addr.lstrip('0') or '0')
    return ' <- '.join(chain[:4]) if chain else loc
wrappers = [f for f in list(calls) + list(sites) if f.startswith('wavelet_noise_no_panic_check::') and 'main' not in f]
for w in sorted(set(wrappers)):
    seen = {w}; todo = [w]; found = set()
    while todo:
        f = todo.pop()
        found |= {(f.split('::')[-1][:30], site_name(a, loc), callee) for a, loc, callee in sites.get(f, ())}
        for c in calls.get(f, ()):
            if c not in seen and not c.startswith('std::') and 'alloc::' not in c: seen.add(c); todo.append(c)
    if found:
        print(w.split('::')[1])
        for f, loc, callee in sorted(found):
            if 'no_panic' in loc and 'checks/no_panic' in loc: continue
            print('   ', loc, callee, 'in', f)
