#!/usr/bin/env python3
"""The MPI back end's tables from benchmarks/distributed/run.sh's output, and the paper estimate of a 10^9-state
catch-task solve on 64 ranks of 24 GB.   estimate.py OUT_DIR [SCALING.jsonl]   (reads scaling.jsonl or the file
named, and halo.jsonl; prints markdown)

Strong scaling: per case and rank count, the run with the least solve time of the repetitions (the machine is
shared: the least-disturbed run), its communication share, and every run's time for the spread.

The estimate (on paper, from measured per-rank figures; the network numbers are assumptions, stated):
  - memory per state: bytes_max_rank / owned_max_rank of the 1-rank noisy catch run (CSR rows, rewards, two value
    vectors, the policy), times 10^9 / 64 states per rank, against 24 GB;
  - compute per sweep: the 1-rank rate (ns per transition and sweep) times the transitions per rank;
  - halo per sweep: the catch task in sample-major order has its successors in the next few ball samples, so a
    block's halo is h ball-sample slices (h measured below from halo.jsonl, in slices), whatever the block's size;
    the values cross the network as 8-byte doubles, from the two neighbouring blocks, with the stated bandwidth
    and latency;
  - reductions: one 5-double MPI_Allreduce per sweep, log2(64) = 6 latency steps;
  - sweeps: Jacobi with McQueen's stopping rule needs at most log(ε(1−γ)/(2γ·span₀)) / log γ sweeps.
"""
import json
import math
import sys
from collections import defaultdict

out = sys.argv[1]
scaling = sys.argv[2] if len(sys.argv) > 2 else "scaling.jsonl"
runs = [json.loads(l) for l in open(f"{out}/{scaling}") if l.strip()]
halo = [json.loads(l) for l in open(f"{out}/halo.jsonl") if l.strip()]

print("### Strong scaling, 1 -> 2 ranks (this 2-core machine, shared with two other engineers' builds)\n")
print("| case | states | transitions | sweeps | ranks | solve (best of 3) | all runs | comm share (best run) | sweep CPU per rank (max, best run) | sweep CPU, all ranks | halo values per sweep | load before (best run) |")
print("|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|")
by = defaultdict(list)
for r in runs:
    by[(r["case"], r["ranks"])].append(r)
best = {}
for (case, ranks), rs in sorted(by.items()):
    b = min(rs, key=lambda r: r["solve_s"])
    best[(case, ranks)] = b
    allt = ", ".join(f"{r['solve_s']:.2f}" for r in rs)
    print(f"| {case} | {b['states']:,} | {b['transitions']:,} | {b['sweeps']} | {ranks} | {b['solve_s']:.3f} s | {allt} | "
          f"{100 * b['comm_share']:.1f} % | {b['compute_cpu_s_max']:.3f} s | {b['compute_cpu_s_total']:.3f} s | "
          f"{b['halo_values']:,} | {b['load_before']} |")
print()
for case in sorted({c for c, _ in best}):
    if (case, 1) in best and (case, 2) in best:
        one, two = best[(case, 1)], best[(case, 2)]
        print(f"- {case}: speed-up {one['solve_s'] / two['solve_s']:.2f}x on 2 ranks (wall); sweep CPU of the busiest "
              f"rank {two['compute_cpu_s_max']:.3f} s against {one['compute_cpu_s_max']:.3f} s on one rank "
              f"({one['compute_cpu_s_max'] / two['compute_cpu_s_max']:.2f}x: the speed-up on two free cores, communication "
              f"apart); compute wall per rank "
              f"{two['compute_s_min']:.2f}-{two['compute_s_max']:.2f} s against {one['compute_s_max']:.2f} s on one rank; "
              f"communication {two['comm_s']:.2f} s (halo exchange and reductions, waits for the other rank included)")
print()

print("### The halo of a block partition (one process, from the rows of the task)\n")
print("| model | states | blocks | owned per block | largest halo | halo / owned (largest) |")
print("|---|---:|---:|---:|---:|---:|")
for h in halo:
    print(f"| {h['case']} | {h['states']:,} | {h['blocks']} | {h['owned_per_block']:,} | {h['halo_max_block']:,} | {h['halo_fraction_max']:.3f} |")
print()

# The halo in slices of the noisy fine catch task: the largest halo over partitions whose blocks span at least
# two slices, divided by the slice (cells x grasp).
slice_states = 51 * 10 * 51 * 2
noisy = [h for h in halo if h["case"].startswith("catch") and not h["case"].endswith("sigma=0")]
spanning = [h for h in noisy if h["owned_per_block"] >= 2 * slice_states]
h_slices = max(h["halo_max_block"] for h in spanning) / slice_states if spanning else float("nan")

ref = min((r for r in runs if r["ranks"] == 1 and "sigma=1" in r["case"]), key=lambda r: r["solve_s"])
bytes_per_state = ref["bytes_max_rank"] / ref["owned_max_rank"]
nnz_per_state = ref["transitions"] / ref["states"]
ns = 1e9 * ref["compute_cpu_s_max"] / (ref["transitions"] * ref["sweeps"])  # CPU time: the rate without the load
N, K, mem = 1e9, 64, 24e9
per_rank = N / K
# A 5 mm grid over the 1 cm task's box: 101 x 19 x 101 cells, grasp flag: the slice of one ball sample.
fine_slice = 101 * 19 * 101 * 2
samples = N / fine_slice
halo_values = h_slices * fine_slice
bandwidth, latency = 5e9, 2e-6  # assumptions: 5 GB/s effective per link, 2 us per message
compute = ns * 1e-9 * per_rank * nnz_per_state
exchange = 2 * latency + halo_values * 8 / bandwidth
reduce = 6 * latency
gamma, eps, span0 = 0.95, 1e-6, 550.0  # rewards span [-50 - 1, 500]: the first sweep's span at most ~550
sweeps = math.ceil(math.log(eps * (1 - gamma) / (2 * gamma * span0)) / math.log(gamma))
print("### A 10^9-state catch-task solve on 64 ranks of 24 GB (estimate on paper)\n")
print(f"- per rank: {per_rank / 1e6:.1f} M states; {bytes_per_state:.0f} B per state measured (noisy 1 cm task, "
      f"{nnz_per_state:.1f} transitions per state): {per_rank * bytes_per_state / 1e9:.1f} GB of {mem / 1e9:.0f} GB")
print(f"- the model: a 5 mm grid over the 1 cm task's box (101 x 19 x 101 cells, grasp flag: {fine_slice:,} states per "
      f"ball sample), {samples:.0f} ball samples; a block holds {per_rank / fine_slice:.0f} samples")
print(f"- halo: {h_slices:.2f} slices per block measured (noisy 1 cm task, blocks of at least two slices) = "
      f"{halo_values / 1e6:.2f} M values, {100 * halo_values / per_rank:.1f} % of a block, {halo_values * 8 / 1e6:.1f} MB per sweep")
print(f"- compute: {ns:.2f} ns of CPU per transition and sweep (measured, one rank): {compute:.2f} s per sweep")
print(f"- communication (assumed {bandwidth / 1e9:.0f} GB/s, {latency * 1e6:.0f} us per message): halo "
      f"{exchange * 1e3:.1f} ms, reduction {reduce * 1e6:.0f} us per sweep: {100 * (exchange + reduce) / (compute + exchange + reduce):.1f} % of a sweep")
print(f"- sweeps: at most {sweeps} (McQueen's rule, gamma {gamma}, epsilon {eps}, first span <= {span0:.0f}); "
      f"the 1 cm task took {ref['sweeps']}")
print(f"- total: at most {sweeps * (compute + exchange + reduce) / 60:.1f} min of sweeps, plus generating the rows "
      f"({ref['generate_s'] / ref['states'] * per_rank / 60:.1f} min per rank at the measured "
      f"{1e6 * ref['generate_s'] / ref['states']:.1f} us per state)")
