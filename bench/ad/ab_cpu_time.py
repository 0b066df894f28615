#!/usr/bin/env python3
# A/B of psdr-bench-ad binaries on a shared machine: each binary in turn, `rounds` times, pinned
# to core 1, 5 repetitions each. Default: BM_Primal, BM_Gradient and BM_Packet, printing the CPU
# time per path (minimum and median over all repetitions) and the ratios. --ratios: BM_Ratios,
# printing the median of each counter. Alternating the binaries spreads the other jobs' load
# over both. --random: BM_Ratios/random_order instead of BM_Ratios/pixel_order (binaries before
# the two orders have one BM_Ratios, on random paths; it is matched either way).
# Usage: ab_cpu_time.py [--ratios [--random]] rounds old/psdr-bench-ad new/psdr-bench-ad
import sys, json, subprocess, statistics, collections
args = sys.argv[1:]
ratios = args[0] == '--ratios'
if ratios: args = args[1:]
order = 'pixel'
if args[0] == '--random': order, args = 'random', args[1:]
rounds = int(args[0]); bins = args[1:]
counters = ('ns_primal_per_path', 'ns_grad_per_path', 'ns_packet_per_path', 'ns_hand_per_path', 'grad_over_primal', 'packet_speedup', 'hand_over_primal')
res = collections.defaultdict(list)
for r in range(rounds):
    for b in bins:
        flags = [f'--benchmark_filter=BM_Ratios/({order}_order|min_time)'] if ratios else \
                ['--benchmark_filter=BM_(Primal|Gradient|Packet)$', '--benchmark_min_time=0.2']
        out = subprocess.run(['taskset', '-c', '1', b, *flags, '--benchmark_repetitions=5', '--benchmark_format=json'],
                             capture_output=True, text=True).stdout
        for x in json.loads(out)['benchmarks']:
            if x.get('run_type') != 'iteration': continue
            if ratios:
                for k in counters: res[(b, k)].append(x[k])
            else:
                res[(b, x['run_name'])].append(x['cpu_time'] * 1000 / 4096)  # us per 4096-path iteration -> ns per path
for b in bins:
    if ratios:
        print(f"{b}: " + ' '.join(f"{k.replace('_per_path', '')} {statistics.median(res[(b, k)]):.2f}" for k in counters))
        continue
    m = {k[1]: (min(v), statistics.median(v)) for k, v in res.items() if k[0] == b}
    p, g, k = m['BM_Primal'], m['BM_Gradient'], m['BM_Packet']
    print(f"{b}: primal {p[0]:.1f}/{p[1]:.1f} grad {g[0]:.1f}/{g[1]:.1f} packet {k[0]:.1f}/{k[1]:.1f} ns (min/median) "
          f"grad/primal {g[0]/p[0]:.2f}/{g[1]/p[1]:.2f} scalar/packet {g[0]/k[0]:.2f}/{g[1]/k[1]:.2f}")
