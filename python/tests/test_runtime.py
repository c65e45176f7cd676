"""The GIL released while the C++ solver runs, progress callbacks (rate-limited, exceptions
propagate), and reference counting: no leak over 10^4 solves (RSS and tracemalloc)."""
import gc
import os
import threading
import time
import tracemalloc

import numpy as np
import pytest

import dtplan


def test_a_python_thread_runs_while_a_solve_is_in_progress(data):
    # SARSOP asked for a zero gap runs until its time limit: a solve of a known length.
    m = dtplan.read_model(data / "grid.pomdp")
    ticks, stop = [], threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    time.sleep(0.01)
    start = time.perf_counter()
    r = dtplan.solve(m, algorithm="sarsop", precision=0.0, timeout=0.5)
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if start <= x <= end]
    assert r.status == "time_limit" and end - start >= 0.5
    # With the GIL held the ticker could not run at all during the solve: no tick, one gap of 0.5 s.
    # Released, it ticks every millisecond or so; the bounds leave room for a loaded machine.
    assert len(during) >= 10, len(during)
    gaps = np.diff([start, *during, end])
    assert gaps.max() < 0.25, gaps.max()


def test_progress_callback_is_called_and_rate_limited(data):
    m = dtplan.read_model(data / "grid.mdp")
    reports = []
    r = dtplan.solve(m, algorithm="vi", progress=reports.append, progress_interval=0.0)
    assert len(reports) == r.iterations and reports[0].stage == "value_iteration"
    assert [x.iteration for x in reports] == list(range(1, r.iterations + 1))
    few = []
    dtplan.solve(m, algorithm="vi", progress=few.append, progress_interval=60.0)
    assert len(few) == 1  # the first report, then none within the interval
    pomdp = []
    s = dtplan.solve(dtplan.read_model(data / "tiger.pomdp"), progress=pomdp.append, progress_interval=0.0)
    assert pomdp and pomdp[-1].stage == "sarsop" and pomdp[-1].lower <= s.upper


def test_progress_does_not_change_the_result(data):
    m = dtplan.read_model(data / "tiger.pomdp")
    a = dtplan.solve(m)
    b = dtplan.solve(m, progress=lambda r: None, progress_interval=0.0)
    assert (a.lower, a.upper, a.iterations) == (b.lower, b.upper, b.iterations)


def test_an_exception_in_the_callback_stops_the_solver(data):
    m = dtplan.read_model(data / "grid.mdp")
    calls = []

    def stop(report):
        calls.append(report.iteration)
        if report.iteration == 3:
            raise KeyError("enough")

    with pytest.raises(KeyError, match="enough"):
        dtplan.solve(m, progress=stop, progress_interval=0.0)
    assert calls == [1, 2, 3]
    with pytest.raises(dtplan.Error, match="not callable"):
        dtplan.solve(m, progress=42)


def _rss_kb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def test_no_leak_over_ten_thousand_solves(data):
    mdp = dtplan.read_model(data / "grid.mdp")
    pomdp = dtplan.read_model(data / "tiger.pomdp")

    first = dtplan.solve(mdp).values[0]

    def work(n):
        for i in range(n):
            r = dtplan.solve(mdp)
            v = r.values  # a view that holds the result
            assert v[0] == first
            if i % 10 == 0:
                p = dtplan.solve(pomdp, algorithm="qmdp")
                p.policy.action(np.array([0.5, 0.5]))
            dtplan.induce(mdp, r).labels

    work(1000)  # warm-up: allocator pools, first-use caches
    gc.collect()
    tracemalloc.start()
    rss0 = _rss_kb()
    snap0 = tracemalloc.take_snapshot()
    work(10000)
    gc.collect()
    snap1 = tracemalloc.take_snapshot()
    rss1 = _rss_kb()
    tracemalloc.stop()
    python_growth = sum(s.size_diff for s in snap1.compare_to(snap0, "filename"))
    print(f"\n10^4 solves: RSS {rss0} -> {rss1} kB ({rss1 - rss0:+d} kB), Python heap {python_growth:+d} B")
    assert rss1 - rss0 < 2048
    assert python_growth < 64 * 1024


def test_call_overhead_on_the_paper_mdp_is_below_five_percent():
    # python/bench/overhead.py measures the same at length; here 10 solves of the paper MDP
    # (the catch task's default configuration, 10,584 states): the Python call's wall time
    # against the solver's own time inside the C++ call.
    m = dtplan.Task.from_config({}).materialise()
    assert m.num_states == 10584
    dtplan.solve(m)
    over, inner = [], []
    for _ in range(10):
        t0 = time.perf_counter()
        r = dtplan.solve(m)
        over.append(time.perf_counter() - t0 - r.time_s)
        inner.append(r.time_s)
    ratio = float(np.median(over) / np.median(inner))
    print(f"\npaper MDP solve: C++ {np.median(inner) * 1e3:.3f} ms, Python overhead {np.median(over) * 1e6:.1f} us "
          f"({100 * ratio:.2f} %)")
    assert ratio < 0.05


def test_ctrl_c_interrupts_a_solve(data):
    import signal

    m = dtplan.read_model(data / "grid.pomdp")
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):  # the timer starts inside: its signal cannot escape the test
        timer.start()
        dtplan.solve(m, algorithm="sarsop", precision=0.0, timeout=20)
    timer.join()
    assert time.perf_counter() - start < 5
