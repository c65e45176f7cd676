"""The catch task from Python against `dtplan catch` / `dtplan simulate-task` on the same
configuration: the materialised tables, the checked probabilities (Figure 7a's P(F<=k unsafe))
and the simulation statistics, bit for bit."""
import json

import numpy as np
import pytest

import dtplan


@pytest.fixture(scope="module")
def catch_report(cli, configs, tmp_path_factory):
    out = tmp_path_factory.mktemp("catch")
    return cli.json("catch", configs / "fig6_free_s1.json", "--out", out, "--episodes", "200", "--seed", "7",
                    "--model-files", "none", "--steps", "12")


@pytest.fixture(scope="module")
def task(configs):
    return dtplan.Task.from_config(configs / "fig6_free_s1.json")


def test_task_sizes_and_tables(task, catch_report):
    assert task.name == "fig6_free_s1" and task.model == "mdp" and not task.is_pomdp
    m = task.materialise()
    assert (m.num_states, m.num_actions, m.num_transitions) == (
        catch_report["states"], catch_report["actions"], catch_report["transitions"])
    assert m.state_names[0] == task.state_name(0) and m.action_names[1] == task.action_name(1)


def test_the_pipeline_equals_dtplan_catch(task, catch_report):
    m = task.materialise()
    sol = dtplan.solve(m)  # dtplan catch plans with value iteration, epsilon 1e-6
    assert sol.iterations == catch_report["solver"]["iterations"]
    chain = dtplan.induce(m, sol, labels=task.labels())
    unsafe = dtplan.check(chain, 'P=? [ F "unsafe" ]')
    goal = dtplan.check(chain, 'P=? [ F "goal" ]')
    assert unsafe.value == catch_report["p_collision"] and goal.value == catch_report["p_goal"]
    by_steps = [dtplan.check(chain, f'P=? [ F<={k} "unsafe" ]').value for k in range(1, 13)]
    assert by_steps == catch_report["p_collision_by_steps"]
    sim = task.simulate(sol, episodes=200, seed=7, traces=10)
    for key in ("catch_rate", "collision_rate", "steps_to_catch_mean", "steps_to_catch_median"):
        assert sim[key] == catch_report[key]
    for key in ("catches", "collisions", "misses", "censored", "catch_rate_95", "sigma_m"):
        assert sim.statistics[key] == catch_report["simulation"][key]


def test_simulate_equals_simulate_task(task, cli, configs, tmp_path):
    m = task.materialise()
    sol = dtplan.solve(m)
    policy = tmp_path / "p.csv"
    with open(policy, "w") as f:
        f.write("state,action\n")
        for s, a in enumerate(sol.policy):
            f.write(f"{task.state_name(s)},{task.action_name(a)}\n")
    for agent, extra in [("grid", []), ("grid", ["--sigma-m", "0.03", "--max-steps", "5"])]:
        kwargs = {"sigma_m": 0.03, "max_steps": 5} if extra else {}
        sim = task.simulate(sol.policy, episodes=100, seed=3, agent=agent, **kwargs)
        j = cli.json("simulate-task", configs / "fig6_free_s1.json", "--policy", policy, "--episodes", "100",
                     "--seed", "3", "--agent", agent, *extra)
        for key in ("catches", "collisions", "misses", "catch_rate", "steps_to_catch_mean", "sigma_m"):
            assert sim.statistics[key] == j[key]
    traces = task.simulate(sol, episodes=5, traces=2).traces
    assert traces["ball"].shape[1] == 3 and set(traces["episode"]) == {0, 1}
    assert len(traces["hand"]) == len(traces["action"]) == len(traces["time"])
    outcomes = sim.outcomes
    assert len(outcomes["outcome"]) == 100 and set(outcomes["outcome"]) <= {"caught", "collided", "missed"}


def test_from_dict_equals_from_file(task, configs):
    with open(configs / "fig6_free_s1.json") as f:
        same = dtplan.Task.from_config(json.load(f))
    a, b = task.materialise(), same.materialise()
    assert np.array_equal(a.probabilities, b.probabilities) and np.array_equal(a.rewards, b.rewards)


def test_paper_default_configuration():
    t = dtplan.Task.from_config({})
    assert (t.num_states, t.num_actions) == (10584, 16)


def test_bad_configuration_names_the_pointer(configs, cli, tmp_path):
    with pytest.raises(dtplan.Error, match="/model"):
        dtplan.Task.from_config({"model": "banana"})
    bad = tmp_path / "bad.json"
    bad.write_text('{"noise": {"sigma": -1}}')
    with pytest.raises(dtplan.Error) as e:
        dtplan.Task.from_config(bad)
    assert "/noise/sigma" in str(e.value)
    assert str(e.value) == cli.error("generate", bad, tmp_path / "out.mdp")


def test_simulate_refuses_a_wrong_policy(task):
    with pytest.raises(dtplan.Error, match="does not fit"):
        task.simulate(np.zeros(3, dtype=int), episodes=1)
    with pytest.raises(dtplan.Error, match="unknown agent"):
        task.simulate(np.zeros(task.num_states, dtype=int), episodes=1, agent="robot")


def test_pomdp_configuration_materialises_as_dtplan_generate(configs, cli, tmp_path):
    t = dtplan.Task.from_config(configs / "fig6_pomdp_static.json")
    assert t.is_pomdp and t.model == "pomdp"
    p = t.materialise()
    assert isinstance(p, dtplan.SparsePomdp) and (p.num_states, p.num_observations) == (404, 404)
    dtplan.write_model(p, tmp_path / "py.pomdp")
    cli.run("generate", configs / "fig6_pomdp_static.json", tmp_path / "cli.pomdp")
    assert (tmp_path / "py.pomdp").read_bytes() == (tmp_path / "cli.pomdp").read_bytes()
    # A state policy runs on a POMDP task's underlying MDP, as dtplan simulate-task does.
    sol = dtplan.solve(p.as_mdp())
    assert t.simulate(sol, episodes=20).statistics["episodes"] == 20


def test_icub_agent_equals_simulate_task(task, cli, configs, tmp_path):
    sol = dtplan.solve(task.materialise())
    policy = tmp_path / "p.csv"
    policy.write_text("state,action\n" + "".join(f"{task.state_name(s)},{task.action_name(a)}\n"
                                                 for s, a in enumerate(sol.policy)))
    sim = task.simulate(sol, episodes=20, seed=2, agent="icub")
    j = cli.json("simulate-task", configs / "fig6_free_s1.json", "--policy", policy, "--episodes", "20", "--seed", "2",
                 "--agent", "icub")
    for key in ("catches", "collisions", "misses", "catch_rate", "steps_to_catch_mean", "agent"):
        assert sim.statistics[key] == j[key]
