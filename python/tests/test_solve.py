"""dtplan.solve against `dtplan solve --json` on the same files: the same algorithms, defaults
and results, bit for bit (JSON numbers and --values CSV are written with round-trip digits)."""
import csv
import filecmp

import numpy as np
import pytest

import dtplan

MDP_ALGORITHMS = ["vi", "gs", "topological", "pi", "mpi"]


def _values_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return np.array([float(r["value"]) for r in rows]), [r["action"] for r in rows]


@pytest.mark.parametrize("algorithm", MDP_ALGORITHMS)
@pytest.mark.parametrize("name", ["grid.mdp", "tiger.pomdp", "grid.pomdp"])
def test_mdp_solvers_equal_the_cli(data, cli, tmp_path, algorithm, name):
    model = dtplan.read_model(data / name)
    mdp = model.as_mdp() if isinstance(model, dtplan.SparsePomdp) else model
    r = dtplan.solve(mdp, algorithm=algorithm)
    out = tmp_path / "values.csv"
    j = cli.json("solve", data / name, "--mdp", "--algorithm", algorithm, "--values", out)
    assert (r.status, r.iterations, r.algorithm, r.epsilon) == (j["status"], j["iterations"], j["algorithm"], j["epsilon"])
    assert r.bound == j["bound"] and r.residual == j["residual"] and r.value_initial == j["value_initial"]
    values, actions = _values_csv(out)
    assert np.array_equal(r.values, values)
    names = mdp.action_names or [str(a) for a in range(mdp.num_actions)]
    assert [names[a] for a in r.policy] == actions


def test_mdp_options_equal_the_cli(data, cli):
    r = dtplan.solve(dtplan.read_model(data / "grid.mdp"), algorithm="gs", epsilon=1e-9, discount=0.9)
    j = cli.json("solve", data / "grid.mdp", "--algorithm", "gs", "--epsilon", "1e-9", "--discount", "0.9")
    assert (r.iterations, r.bound, r.value_initial, r.discount) == (j["iterations"], j["bound"], j["value_initial"], 0.9)


@pytest.mark.parametrize("algorithm", ["sarsop", "pbvi", "qmdp", "fib"])
@pytest.mark.parametrize("name", ["tiger.pomdp", "grid.pomdp"])
def test_pomdp_solvers_equal_the_cli(data, cli, tmp_path, algorithm, name):
    r = dtplan.solve(dtplan.read_model(data / name), algorithm=algorithm, precision=1e-3)
    out = tmp_path / "cli.policy"
    j = cli.json("solve", data / name, "--algorithm", algorithm, "--precision", "1e-3", "--policy", out)
    assert (r.lower, r.upper, r.status) == (j["lower"], j["upper"], j["status"])
    assert (len(r.policy), r.iterations, r.backups, r.beliefs) == (j["alpha_vectors"], j["iterations"], j["backups"], j["beliefs"])
    mine = tmp_path / "py.policy"
    dtplan.write_policy(r.policy, mine, model=name)
    assert filecmp.cmp(mine, out, shallow=False)


def test_the_issue_example_tiger_sarsop(data, cli):
    r = dtplan.solve(dtplan.read_model(data / "tiger.pomdp"), algorithm="sarsop", precision=1e-3)
    j = cli.json("solve", data / "tiger.pomdp", "--algorithm", "sarsop", "--precision", "1e-3")
    assert (r.lower, r.upper) == (j["lower"], j["upper"])
    assert r.status == "gap_reached" and r.gap <= 1e-3 and r.bound == r.upper - r.lower


def test_horizon_and_discount_equal_the_cli(data, cli):
    m = dtplan.read_model(data / "tiger.pomdp")
    for args, kwargs in [(["--horizon", "5"], {"horizon": 5}), (["--discount", "0.9"], {"discount": 0.9})]:
        r = dtplan.solve(m, algorithm="sarsop", **kwargs)
        j = cli.json("solve", data / "tiger.pomdp", "--algorithm", "sarsop", *args)
        assert (r.lower, r.upper) == (j["lower"], j["upper"])
        if "horizon" in kwargs:
            assert r.unrolled_states == j["unrolled_states"]


def test_bad_mdp_options_raise(data, cli):
    m = dtplan.read_model(data / "grid.mdp")
    with pytest.raises(dtplan.Error) as e:
        dtplan.solve(m, algorithm="nope")
    assert str(e.value) == cli.error("solve", data / "grid.mdp", "--algorithm", "nope")
    with pytest.raises(dtplan.Error, match="invalid epsilon"):
        dtplan.solve(m, epsilon=-1.0)
    with pytest.raises(dtplan.Error) as e:
        dtplan.solve(m, timeout=0.0)
    assert e.value.expected == "a positive number of seconds" and e.value.found == "0.000000"
    with pytest.raises(dtplan.Error, match="precision is a POMDP option"):
        dtplan.solve(m, precision=1e-3)


def test_bad_pomdp_options_raise(data):
    m = dtplan.read_model(data / "tiger.pomdp")
    with pytest.raises(dtplan.Error, match="invalid precision"):
        dtplan.solve(m, precision=-1.0)
    with pytest.raises(dtplan.Error, match="MDP algorithm"):
        dtplan.solve(m, algorithm="vi")
    with pytest.raises(dtplan.Error, match="epsilon is an MDP option"):
        dtplan.solve(m, epsilon=1e-3)
    with pytest.raises(dtplan.Error, match="not a model"):
        dtplan.solve("tiger.pomdp")


def test_results_own_their_arrays(data):
    m = dtplan.read_model(data / "grid.mdp")
    values, expected = dtplan.solve(m).values, np.array(dtplan.solve(m).values)
    import gc

    gc.collect()
    assert values.shape == (9,) and not values.flags.writeable and np.array_equal(values, expected)


def test_timeout_is_a_status(data):
    r = dtplan.solve(dtplan.read_model(data / "grid.pomdp"), precision=0.0, timeout=0.2)
    assert r.status == "time_limit" and r.lower <= r.upper
