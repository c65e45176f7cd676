#!/usr/bin/python3
"""The Python call overhead on the paper MDP's solve (issue: < 5 % over the C++ call).

usage: /usr/bin/python3 python/bench/overhead.py [REPS] [DTPLAN_CLI]

The paper MDP is the catch task's default configuration (10,584 states, 16 actions),
materialised once. Each repetition times dtplan.solve(m) (value iteration, epsilon 1e-6) from
Python with perf_counter, beside the solver's own wall-clock time inside the C++ call
(MdpSolution.time_s, the figure `dtplan solve --json` reports as time_s). The overhead is the
difference: argument conversion, the GIL released and re-taken, the result object. With the
command-line tool given, `dtplan solve` on the same model written as .mdp is timed too (its
time_s, the same solver call from C++).
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import dtplan


def main():
    reps = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    cli = sys.argv[2] if len(sys.argv) > 2 else os.environ.get("DTPLAN_CLI")
    task = dtplan.Task.from_config({})
    m = task.materialise()
    print(f"paper MDP: {m.num_states} states, {m.num_actions} actions, {m.num_transitions} transitions")
    dtplan.solve(m)  # warm-up
    wall, inner, cpu = [], [], []
    for _ in range(reps):
        c0, t0 = time.thread_time(), time.perf_counter()
        r = dtplan.solve(m)
        wall.append(time.perf_counter() - t0)
        cpu.append(time.thread_time() - c0)  # the solver runs in this thread
        inner.append(r.time_s)
    over = [w - i for w, i in zip(wall, inner)]
    med_wall, med_inner, med_over = statistics.median(wall), statistics.median(inner), statistics.median(over)
    print(f"{reps} solves ({r.algorithm}, {r.iterations} sweeps, {r.status})")
    print(f"python call  median {med_wall * 1e3:9.3f} ms")
    print(f"C++ solve    median {med_inner * 1e3:9.3f} ms (MdpSolution.time_s)")
    print(f"overhead     median {med_over * 1e6:9.1f} us = {100 * med_over / med_inner:.3f} % of the C++ call")
    print(f"CPU time of the call median {statistics.median(cpu) * 1e3:.3f} ms (wall above it: other processes' load)")
    result = {"states": m.num_states, "reps": reps, "python_ms": med_wall * 1e3, "cpp_ms": med_inner * 1e3,
              "overhead_us": med_over * 1e6, "overhead_percent": 100 * med_over / med_inner,
              "cpu_ms": statistics.median(cpu) * 1e3}
    if cli:
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "paper.mdp")
            dtplan.write_model(m, path)
            times = []
            for _ in range(min(reps, 10)):
                j = json.loads(subprocess.run([cli, "solve", path, "--json"], capture_output=True, text=True,
                                              check=True).stdout)
                times.append(j["time_s"])
            med_cli = statistics.median(times)
            print(f"dtplan solve median {med_cli * 1e3:9.3f} ms (its time_s on the same model, {len(times)} runs)")
            result["cli_ms"] = med_cli * 1e3
    print(json.dumps(result))


if __name__ == "__main__":
    main()
