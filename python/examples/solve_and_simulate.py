#!/usr/bin/python3
"""Solve a Cassandra .pomdp file with the SARSOP-like solver, then simulate the policy.

usage: PYTHONPATH=build/.../python /usr/bin/python3 python/examples/solve_and_simulate.py [MODEL.pomdp] [EPISODES]

The default model is the tiger problem of tests/data. The solver's bounds [lower, upper] on
V*(b0) are set beside the policy's Monte-Carlo value (dtplan.simulate, as `dtplan simulate`:
states drawn from b0, the policy's action at the tracked belief) and, for a small model, its
exact value. One episode is then traced step by step with a BeliefUpdater: the action the
policy takes at each belief, the observation drawn, and the belief it leads to.
"""
import pathlib
import sys

import numpy as np

import dtplan

DEFAULT = pathlib.Path(__file__).resolve().parents[2] / "tests" / "data" / "tiger.pomdp"


def name(names, i):
    return names[i] if i < len(names) else str(i)


def main():
    path = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT
    episodes = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    model = dtplan.read_model(path)
    result = dtplan.solve(model, algorithm="sarsop", precision=1e-3, timeout=60)
    print(f"{path.name}: {model.num_states} states, {model.num_actions} actions, {model.num_observations} observations")
    print(f"sarsop: {result.status}, V*(b0) in [{result.lower:.6f}, {result.upper:.6f}], "
          f"{len(result.policy)} alpha vectors, {result.time_s:.3f} s")

    sim = dtplan.simulate(model, result.policy, episodes=episodes, seed=1)
    print(f"simulated: {sim['episodes']} episodes of {sim['horizon']} steps, "
          f"mean discounted reward {sim['mean']:.4f} +- {sim['half_width']:.4f} (95%)")
    if model.num_states <= 50 and model.discount < 1:
        exact = dtplan.evaluate(model, result.policy, tolerance=1e-4)
        print(f"exact value of the policy: [{exact['lower']:.6f}, {exact['upper']:.6f}]")

    # One episode, traced: the true state is drawn from T, the observation from O.
    rng = np.random.default_rng(7)
    draw = lambda indices, p: int(indices[rng.choice(len(indices), p=p / p.sum())])
    updater = dtplan.BeliefUpdater(model)
    belief = dtplan.initial_belief(model)
    state = draw(belief.states, belief.probabilities)
    for step in range(5):
        a = result.policy.action(belief)
        nxt, p = model.transitions(state, a)
        state = draw(nxt, p)
        obs, q = model.observations(a, state)
        o = draw(obs, q)
        belief = updater.update(belief, a, o)
        shown = ", ".join(f"{name(model.state_names, s)}: {b:.3f}" for s, b in zip(belief.states, belief.probabilities))
        print(f"step {step}: {name(model.action_names, a)} -> observe {name(model.observation_names, o)}; belief {{{shown}}}")


if __name__ == "__main__":
    main()
