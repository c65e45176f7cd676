"""The public benchmark files (DTPLAN_BENCHMARK_DATA, ../shared/benchmarks): read, solved and
checked from Python as the dtplan tool does on the same files. Skipped without the data (failed
instead under DTPLAN_REQUIRE_BENCHMARK_DATA)."""
import pytest

import dtplan


@pytest.mark.parametrize("name", ["pomdp/cassandra/4x3.95.POMDP", "pomdp/rocksample-zmdp/RockSample_4_4.pomdp",
                                  "pomdp/sarsop-pomdpx/Hallway.pomdpx"])
def test_pomdp_benchmarks_solve_as_the_cli(benchmark_data, cli, name):
    path = benchmark_data / name
    if not path.exists():
        pytest.fail(f"{path} is missing from the benchmark data")
    m = dtplan.read_model(path)
    args = ["--precision", "1e-2", "--timeout", "20"] if "Hallway" not in name else ["--algorithm", "qmdp"]
    kwargs = {"precision": 1e-2, "timeout": 20} if "Hallway" not in name else {"algorithm": "qmdp"}
    r = dtplan.solve(m, **kwargs)
    j = cli.json("solve", path, *args)
    assert (m.num_states, m.num_actions, m.num_observations) == (j["states"], j["actions"], j["observations"])
    if r.status != "time_limit" and j["status"] != "time_limit":  # a time limit stops them at different points
        assert (r.lower, r.upper, r.status) == (j["lower"], j["upper"], j["status"])


def test_prism_benchmark_checks_as_the_cli(benchmark_data, cli):
    d = benchmark_data / "dtmc" / "dice"
    if not (d / "dice.tra").exists():
        pytest.fail(f"{d} is missing from the benchmark data")
    chain = dtplan.read_model(d / "dice.tra", lab=d / "dice.lab", srew=[d / "dice.srew"],
                              trew=[d / "dice.trew"])
    for prop in ['P=? [ F "target" ]', 'P=? [ F<=10 "target" ]', 'R{"coin_flips"}=? [ F "done" ]']:
        r = dtplan.check(chain, prop)
        j = cli.json("check", d / "dice.tra", d / "dice.lab", prop, "--srew", d / "dice.srew", "--trew", d / "dice.trew")
        assert (r.value, r.error_bound, r.iterations) == (j["value"], j["error_bound"], j["iterations"])
