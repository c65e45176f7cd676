"""induce / check / counterexample / constrained synthesis against `dtplan check` and
`dtplan counterexample` on the same files (JSON values and --values CSV, bit for bit)."""
import csv

import numpy as np
import pytest

import dtplan


def _values_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in ("value", "lower", "upper")}


def _number(x):
    """A JSON number as dtplan prints it: null for an infinite value."""
    return float("inf") if x is None else x


def _names_as_labels(m):
    return {name: [s] for s, name in enumerate(m.state_names)}


def _csv_policy(m, path):
    """A policy CSV (state,action[,probability]) as the dense array induce() takes."""
    probs = np.zeros((m.num_states, m.num_actions))
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    index = lambda name, names: names.index(name) if name in names else int(name)  # a name or an index
    for r in csv.DictReader(rows):
        probs[index(r["state"], m.state_names), index(r["action"], m.action_names)] = float(r.get("probability") or 1.0)
    return probs


@pytest.mark.parametrize("policy_file", ["careful.csv", "mixed.csv"])
@pytest.mark.parametrize("prop", ['P=? [ F "collision" ]', 'P<=0.1 [ F "collision" ]', 'R=? [ F "goal" ]',
                                  'P=? [ F<=3 "goal" ]'])
def test_induced_check_equals_the_cli(data, cli, tmp_path, policy_file, prop):
    v = data / "verify"
    m = dtplan.read_model(v / "task.mdp")
    chain = dtplan.induce(m, _csv_policy(m, v / policy_file), labels=_names_as_labels(m))
    r = dtplan.check(chain, prop)
    out = tmp_path / "values.csv"
    j = cli.json("check", "--model", v / "task.mdp", "--policy", v / policy_file, prop, "--values", out)
    assert r.value == _number(j["value"]) and r.error_bound == j["error_bound"]
    assert (r.status, r.iterations, r.num_states) == (j["status"], j["iterations"], j["states"])
    if "holds" in j:
        assert (r.holds, r.undecided) == (j["holds"], j["undecided"])
        assert r.satisfied[0] == r.holds  # state 0, "home", is the initial state
    else:
        assert r.satisfied is None
    per_state = _values_csv(out)
    for k in ("values", "lower", "upper"):
        assert np.array_equal(getattr(r, k), per_state[k.rstrip("s") if k == "values" else k])


def test_deterministic_policy_from_a_solution(data, cli, tmp_path):
    m = dtplan.read_model(data / "grid.mdp")
    sol = dtplan.solve(m)
    policy_csv = tmp_path / "p.csv"
    cli.run("solve", data / "grid.mdp", "--policy", policy_csv)
    chain = dtplan.induce(m, sol, name_labels=True)  # the labels dtplan check --model gives
    assert set(chain.labels) == {"init", *m.state_names}
    assert np.array_equal(chain.policy, sol.policy)
    for prop in ['P=? [ F<=4 "c22" ]', 'P=? [ !"c11" U "c22" ]', 'P>=0.99 [ F "c22" ]']:
        r = dtplan.check(chain, prop)
        j = cli.json("check", "--model", data / "grid.mdp", "--policy", policy_csv, prop)
        assert (r.value, r.error_bound) == (j["value"], j["error_bound"])
    assert np.array_equal(chain.state_rewards, [m.reward(s, a) for s, a in enumerate(sol.policy)])


def test_exported_chain_files_equal_the_cli(data, cli, tmp_path):
    v = data / "verify"
    m = dtplan.read_model(v / "task.mdp")
    chain = dtplan.induce(m, _csv_policy(m, v / "mixed.csv"), labels=_names_as_labels(m))
    cli.run("check", "--model", v / "task.mdp", "--policy", v / "mixed.csv", 'P=? [ F "goal" ]',
            "--export", tmp_path / "cli")
    dtplan.write_model(chain, tmp_path / "py.tra")
    dtplan.write_model(chain, tmp_path / "py.drn")
    assert (tmp_path / "py.tra").read_text() == (tmp_path / "cli.tra").read_text()
    assert (tmp_path / "py.lab").read_text() == (tmp_path / "cli.lab").read_text()
    # Reading the files back: a SparseDtmc that checks as the CLI does on the same files.
    for f in ("cli.drn", "cli.tra"):
        drn = f.endswith(".drn")
        d = dtplan.read_model(tmp_path / f) if drn else dtplan.read_model(tmp_path / f, srew=[tmp_path / "cli.srew"])
        assert isinstance(d, dtplan.SparseDtmc) and d.num_states == 3
        assert np.array_equal(d.reward_structures[list(d.reward_structures)[0]][0], chain.state_rewards)
        args = [tmp_path / f] if drn else [tmp_path / "cli.tra", tmp_path / "cli.lab"]
        extra = [] if drn else ["--srew", tmp_path / "cli.srew"]  # after the property: --srew takes several files
        for prop in ['P=? [ F "collision" ]', 'R=? [ F "goal" ]']:
            r = dtplan.check(d, prop, exact=True)
            j = cli.json("check", *args, prop, "--exact", *extra)
            assert (r.value, r.error_bound, r.method) == (_number(j["value"]), j["error_bound"], j["method"])


def test_bad_property_raises_the_parser_message(data, cli):
    m = dtplan.read_model(data / "verify" / "task.mdp")
    chain = dtplan.induce(m, np.zeros(3, dtype=int))
    for prop in ['P=? [ F "collision" ', 'P=? [ X ]', 'Q=? [ F "goal" ]']:
        with pytest.raises(dtplan.Error) as e:
            dtplan.check(chain, prop)
        assert str(e.value) == cli.error("check", "--model", data / "verify" / "task.mdp", "--policy",
                                         data / "verify" / "careful.csv", prop)
    with pytest.raises(dtplan.Error, match='unknown label "nowhere"'):
        dtplan.check(chain, 'P=? [ F "nowhere" ]')
    with pytest.raises(dtplan.Error, match="invalid precision"):
        dtplan.check(chain, 'P=? [ F "init" ]', precision=-1.0)


def test_bad_policies_raise(data):
    m = dtplan.read_model(data / "verify" / "task.mdp")
    with pytest.raises(dtplan.Error, match="does not fit"):
        dtplan.induce(m, np.zeros(4, dtype=int))
    with pytest.raises(dtplan.Error, match="does not have"):
        dtplan.induce(m, np.array([0, 5, 0]))
    with pytest.raises(dtplan.Error, match="randomised policy row of state 0"):
        dtplan.induce(m, np.array([[0.5, 0.4], [1, 0], [1, 0]]))


def test_counterexample_equals_the_cli(data, cli, tmp_path):
    v = data / "verify"
    m = dtplan.read_model(v / "task.mdp")
    chain = dtplan.induce(m, _csv_policy(m, v / "mixed.csv"), labels=_names_as_labels(m))
    dtplan.write_model(chain, tmp_path / "c.tra")
    prop = 'P<=0.1 [ F "collision" ]'
    d = dtplan.read_model(tmp_path / "c.tra")
    r = dtplan.counterexample(d, prop, max_paths=10000)
    j = cli.json("counterexample", tmp_path / "c.tra", tmp_path / "c.lab", prop, "--max-paths", "10000")
    assert (r.status, r.mass, r.probability, r.violated) == (j["status"], j["mass"], j["probability"], j["violated"])
    assert [(p, list(s)) for p, s in r.paths] == [(p["probability"], p["states"]) for p in j["paths"]]
    assert list(r.subsystem_states) == j["subsystem"]["states"]
    assert r.subsystem_probability == j["subsystem"]["probability"]
    assert isinstance(r.subsystem, dtplan.SparseDtmc)
    # The same on the induced view directly.
    r2 = dtplan.counterexample(chain, prop, max_paths=10000)
    assert r2.mass == r.mass and len(r2.paths) == len(r.paths)


def test_constrained_synthesis_meets_epsilon_by_the_checker():
    # home: "careful" reaches the goal with 0.5 (else stays) for 1; "fast" reaches it with 0.8 for 3
    # but collides with 0.2. Undiscounted: careful earns 2, fast 3 at risk 0.2.
    T = np.zeros((2, 3, 3))
    T[0, 0, [0, 1]] = 0.5
    T[1, 0, [1, 2]] = [0.8, 0.2]
    T[:, 1, 1] = T[:, 2, 2] = 1.0
    m = dtplan.SparseMdp.from_arrays(T, np.array([[1.0, 3.0], [0, 0], [0, 0]]), 1.0)
    unsafe = np.array([False, False, True])
    c = dtplan.solve_constrained(m, unsafe, epsilon=0.1)
    assert c.status == "constrained" and c.meets_epsilon and c.mixing_state == 0
    assert list(c.feasible_policy)[0] == 0 and list(c.infeasible_policy)[0] == 1
    # The answer, induced and checked here, has the risk the synthesis reports.
    chain = dtplan.induce(m, c.policy, labels={"unsafe": unsafe})
    r = dtplan.check(chain, 'P=? [ F "unsafe" ]', precision=1e-12)
    assert r.value == pytest.approx(c.checked_risk, abs=1e-12) and r.value <= 0.1 + 1e-9
    assert c.policy.shape == (3, 2) and np.allclose(c.policy.sum(axis=1), 1.0)
    assert c.reward == pytest.approx(2.0 + 0.5 * (3.0 - 2.0), abs=1e-6)  # risk 0.1: fast half the time
    low = dtplan.min_risk(m, [2])
    assert low["value"] == 0.0 == c.min_risk and list(low["policy"])[0] == 0
    assert dtplan.solve_constrained(m, [2], epsilon=0.5).status == "unconstrained"
    with pytest.raises(dtplan.Error, match="out of range"):
        dtplan.solve_constrained(m, [7])
