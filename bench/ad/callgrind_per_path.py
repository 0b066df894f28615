#!/usr/bin/env python3
# Instructions per path of psdr-bench-ad binaries (callgrind, load-independent): one 4096-path
# iteration of BM_Primal, BM_Gradient, BM_Packet and BM_Hand each; inclusive Ir of run_grad /
# run_packet / run_hand, less what the fixture's check ran of them, and of BM_Primal less the
# fixture's construction. Usage: callgrind_per_path.py bin...
import sys, subprocess, tempfile, os
def inclusive(binary, bench):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, 'callgrind.out')
        subprocess.run(['valgrind', '--tool=callgrind', f'--callgrind-out-file={out}', binary,
                        f'--benchmark_filter={bench}$', '--benchmark_min_time=0.001'], capture_output=True)
        ann = subprocess.run(['callgrind_annotate', '--inclusive=yes', out], capture_output=True, text=True).stdout
    ir = {}
    for line in ann.splitlines():
        for fn in ('run_grad(', 'run_packet(', 'run_hand(', 'BM_Primal(', 'fixture()'):
            # All clones (constprop: the fixture's calls) but the cold parts (entered from the hot
            # part, their inclusive cost counts the hot part's again).
            if fn in line and '.cold' not in line: ir[fn] = ir.get(fn, 0) + int(line.split()[0].replace(',', ''))
    return ir
for b in sys.argv[1:]:
    p = inclusive(b, 'BM_Primal')  # the fixture's check runs run_grad, run_hand and run_packet
    p.setdefault('run_packet(', 0)  # (binaries before 2026-12-20 did not check the packet)
    primal = (p['BM_Primal('] - p['fixture()']) / 4096
    grad = (inclusive(b, 'BM_Gradient')['run_grad('] - p['run_grad(']) / 4096
    packet = (inclusive(b, 'BM_Packet')['run_packet('] - p['run_packet(']) / 4096
    hand = (inclusive(b, 'BM_Hand')['run_hand('] - p['run_hand(']) / 4096
    print(f"{b}: Ir/path primal {primal:.0f} grad {grad:.0f} packet {packet:.0f} hand {hand:.0f}  "
          f"grad/primal {grad/primal:.2f} scalar/packet {grad/packet:.2f} hand/primal {hand/primal:.2f}")
