"""Beliefs, alpha-vector policies, APPL .policy files and POMDP policy evaluation, against
`dtplan simulate` and the solver's own figures on the same files."""
import numpy as np
import pytest

import dtplan


@pytest.fixture(scope="module")
def tiger(data):
    return dtplan.read_model(data / "tiger.pomdp")


def test_belief_update_on_the_tiger(tiger):
    # Listening (action 0) from the uniform belief: the tiger is heard on its side with 0.85.
    names = tiger.observation_names
    hear_left = names.index("tiger-left") if "tiger-left" in names else 0
    u = dtplan.BeliefUpdater(tiger)
    b0 = dtplan.initial_belief(tiger)
    assert np.allclose(b0.to_numpy(2), [0.5, 0.5])
    listen = tiger.action_names.index("listen")
    assert u.observation_probability(b0, listen, hear_left) == pytest.approx(0.5)
    b1 = u.update(b0, listen, hear_left)
    assert b1.to_numpy(2) == pytest.approx([0.85, 0.15])
    b2 = u.update(b1, listen, hear_left)  # twice: 0.85^2 / (0.85^2 + 0.15^2)
    assert b2.to_numpy(2)[0] == pytest.approx(0.85**2 / (0.85**2 + 0.15**2))
    assert dtplan.update(tiger, np.array([0.5, 0.5]), listen, hear_left).to_numpy(2) == pytest.approx([0.85, 0.15])
    assert u.predict({0: 1.0}, listen).to_numpy(2) == pytest.approx([1.0, 0.0])


def test_belief_errors(tiger):
    u = dtplan.BeliefUpdater(tiger)
    with pytest.raises(dtplan.Error, match="index out of range"):
        u.update(np.array([0.5, 0.5]), 7, 0)
    with pytest.raises(dtplan.Error, match="wrong shape"):
        u.update(np.array([0.5, 0.25, 0.25]), 0, 0)
    with pytest.raises(dtplan.Error):
        dtplan.Belief(np.array([0.5, 0.6]))  # not a distribution


def test_policy_value_is_the_solvers_lower_bound(tiger):
    r = dtplan.solve(tiger, algorithm="sarsop")
    b0 = dtplan.initial_belief(tiger)
    assert r.policy.value(b0) == r.lower  # lower is max over alpha of alpha.b0
    assert r.policy.value(np.array([0.5, 0.5])) == r.lower
    k = r.policy.best(b0)
    assert r.policy.action(b0) == r.policy.actions[k]
    assert r.policy.vectors.shape == (len(r.policy), 2)
    assert float(r.policy.vectors[k] @ np.array([0.5, 0.5])) == pytest.approx(r.lower)
    # The executed policy's exact value lies within the solver's bounds.
    exact = dtplan.evaluate(tiger, r.policy, tolerance=1e-4)
    assert r.lower - 1e-4 <= exact["lower"] and exact["upper"] <= r.upper + 1e-4


def test_policy_files_round_trip_and_match_the_cli(tiger, data, cli, tmp_path):
    out = tmp_path / "cli.policy"
    cli.run("solve", data / "tiger.pomdp", "--policy", out)
    read = dtplan.read_policy(out)
    mine = dtplan.solve(tiger).policy
    assert np.array_equal(read.vectors, mine.vectors) and np.array_equal(read.actions, mine.actions)
    built = dtplan.AlphaVectorPolicy(mine.vectors, mine.actions)
    assert built.value({0: 0.3, 1: 0.7}) == mine.value(np.array([0.3, 0.7]))
    with pytest.raises(dtplan.Error, match="no-such"):
        dtplan.read_policy(tmp_path / "no-such.policy")


def test_simulate_equals_dtplan_simulate(tiger, data, cli, tmp_path):
    out = tmp_path / "p.policy"
    cli.run("solve", data / "tiger.pomdp", "--policy", out)
    policy = dtplan.read_policy(out)
    for episodes, horizon, seed in [(500, 0, 1), (200, 10, 5)]:
        s = dtplan.simulate(tiger, policy, episodes=episodes, horizon=horizon, seed=seed)
        j = cli.json("simulate", data / "tiger.pomdp", out, "--episodes", episodes, "--horizon", horizon,
                     "--seed", seed)
        for key in ("mean", "half_width", "low", "high", "stddev", "episodes", "horizon"):
            assert s[key] == j[key]


def test_simulate_refuses_a_policy_of_another_model(tiger, data):
    grid = dtplan.read_model(data / "grid.pomdp")
    with pytest.raises(dtplan.Error, match="does not fit"):
        dtplan.simulate(tiger, dtplan.solve(grid, algorithm="qmdp").policy, episodes=1)
