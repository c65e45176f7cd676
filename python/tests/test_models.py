"""Models: read_model, write_model, the CSR views, construction from numpy and scipy.sparse,
and errors with the library's message."""
import filecmp

import numpy as np
import pytest

import dtplan


def test_read_pomdp_sizes_match_the_cli(data, cli):
    m = dtplan.read_model(data / "tiger.pomdp")
    assert isinstance(m, dtplan.SparsePomdp)
    info = cli.json("info", data / "tiger.pomdp")
    assert (m.num_states, m.num_actions, m.num_observations) == (info["states"], info["actions"], info["observations"])
    assert m.num_transitions == info["transitions_nnz"] and m.num_observation_entries == info["observations_nnz"]
    assert m.check() == [] and info["check"]["ok"]
    assert m.discount == info["discount"]


def test_read_mdp_and_views(data):
    m = dtplan.read_model(data / "grid.mdp")
    assert isinstance(m, dtplan.SparseMdp)
    assert (m.num_states, m.num_actions) == (9, 4)
    assert m.state_names[0] == "c00" and m.action_names == ["N", "S", "E", "W"]
    nxt, p = m.transitions(0, 1)  # S from c00: c10 with 0.8, else stay
    assert list(nxt) == [0, 3] and list(p) == [0.2, 0.8]
    assert not p.flags.writeable and not m.rewards.flags.writeable
    with pytest.raises(ValueError):
        p[0] = 1.0
    # The views share the model's memory: the CSR arrays, sliced, are the row.
    lo, hi = m.row_offsets[1], m.row_offsets[2]
    assert np.shares_memory(m.columns, nxt) and list(m.columns[lo:hi]) == [0, 3]
    assert m.rewards.shape == (9, 4) and m.rewards[0, 0] == m.reward(0, 0)
    assert m.initial_state == 0 and m.initial_distribution == {0: 1.0}
    assert m.check() == []


def test_views_keep_the_model_alive(data):
    p = dtplan.read_model(data / "grid.mdp").transitions(0, 1)[1]
    import gc

    gc.collect()
    assert list(p) == [0.2, 0.8]


def test_as_mdp_keeps_the_pomdp_alive(data):
    mdp = dtplan.read_model(data / "tiger.pomdp").as_mdp()
    import gc

    gc.collect()
    assert mdp.num_states == 2 and mdp.transitions(0, 0)[0].size > 0


@pytest.mark.parametrize("name,ext", [("tiger.pomdp", ".pomdp"), ("grid.mdp", ".mdp"), ("grid.pomdp", ".pomdpx"),
                                      ("tiger.pomdp", ".mdp")])
def test_write_model_is_the_cli_convert(data, cli, tmp_path, name, ext):
    m = dtplan.read_model(data / name)
    if ext == ".mdp" and isinstance(m, dtplan.SparsePomdp):
        m = m.as_mdp()
    mine, theirs = tmp_path / ("py" + ext), tmp_path / ("cli" + ext)
    dtplan.write_model(m, mine)
    cli.run("convert", data / name, theirs)
    assert filecmp.cmp(mine, theirs, shallow=False)
    back = dtplan.read_model(mine)
    assert back.num_states == m.num_states and np.array_equal(back.probabilities, m.probabilities)


@pytest.mark.parametrize("bad", ["probability-above-one.pomdp", "unknown-state.pomdp", "transition-row-sum.pomdp",
                                 "missing-colon.pomdp", "xml-unclosed.pomdpx", "empty-file.pomdp"])
def test_malformed_file_raises_the_library_message(data, cli, bad):
    path = data / "bad" / bad
    with pytest.raises(dtplan.Error) as e:
        dtplan.read_model(path)
    assert str(e.value) == cli.error("info", path)
    assert isinstance(e.value, ValueError)
    assert e.value.file == str(path) and e.value.line > 0


def test_missing_file():
    with pytest.raises(dtplan.Error, match="no-such-file"):
        dtplan.read_model("no-such-file.pomdp")


def _grid_arrays(m):
    T = np.zeros((m.num_actions, m.num_states, m.num_states))
    for s in range(m.num_states):
        for a in range(m.num_actions):
            nxt, p = m.transitions(s, a)
            T[a, s, nxt] = p
    return T


def test_mdp_from_numpy_equals_the_file(data):
    m = dtplan.read_model(data / "grid.mdp")
    built = dtplan.SparseMdp.from_arrays(_grid_arrays(m), np.array(m.rewards), m.discount)
    assert np.array_equal(built.row_offsets, m.row_offsets)
    assert np.array_equal(built.columns, m.columns)
    assert np.array_equal(built.probabilities, m.probabilities)
    assert np.array_equal(built.rewards, m.rewards)
    a, b = dtplan.solve(built), dtplan.solve(m)
    assert np.array_equal(a.values, b.values)


def test_mdp_from_scipy_sparse(data):
    scipy_sparse = pytest.importorskip("scipy.sparse")
    m = dtplan.read_model(data / "grid.mdp")
    T = [scipy_sparse.csr_matrix(t) for t in _grid_arrays(m)]
    built = dtplan.SparseMdp.from_arrays(T, np.array(m.rewards), m.discount)
    assert np.array_equal(built.probabilities, m.probabilities)
    csr = dtplan.transition_matrix(m)
    assert csr.shape == (36, 9) and csr[1 * 4 + 1, 4] == pytest.approx(0.8)


def test_pomdp_from_arrays_equals_the_file(data):
    m = dtplan.read_model(data / "tiger.pomdp")
    T = _grid_arrays(m)
    O = np.zeros((m.num_actions, m.num_states, m.num_observations))
    for a in range(m.num_actions):
        for s in range(m.num_states):
            o, p = m.observations(a, s)
            O[a, s, o] = p
    b0 = np.array([m.initial_distribution.get(s, 0.0) for s in range(m.num_states)])
    built = dtplan.SparsePomdp.from_arrays(T, np.array(m.rewards), O, m.discount, initial=b0)
    assert np.array_equal(built.observation_probabilities, m.observation_probabilities)
    r1 = dtplan.solve(built, algorithm="sarsop")
    r2 = dtplan.solve(m, algorithm="sarsop")
    assert (r1.lower, r1.upper) == (r2.lower, r2.upper)


def test_builder_errors_name_the_row():
    T = np.array([[[0.5, 0.4], [0.0, 1.0]]])
    with pytest.raises(dtplan.Error, match=r"row \(state 0, action 0\)"):
        dtplan.SparseMdp.from_arrays(T, np.zeros((2, 1)), 0.9)
    with pytest.raises(dtplan.Error, match="discount"):
        dtplan.SparseMdp.from_arrays(np.array([np.eye(2)]), np.zeros((2, 1)), 1.5)
    with pytest.raises(dtplan.Error, match="wrong shape"):
        dtplan.SparseMdp.from_arrays(np.array([np.eye(2)]), np.zeros((3, 1)), 0.9)


def test_dtmc_from_arrays_and_labels():
    P = np.array([[0.0, 0.5, 0.5], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    d = dtplan.SparseDtmc.from_arrays(P, labels={"goal": [1], "bad": np.array([False, False, True])})
    assert d.num_states == 3 and d.num_transitions == 4
    assert list(d.labels["goal"]) == [False, True, False]
    r = dtplan.check(d, 'P=? [ F "goal" ]')
    assert r.value == 0.5 and r.status == "exact"


def test_repr(data):
    assert repr(dtplan.read_model(data / "tiger.pomdp")).startswith("SparsePomdp(num_states=2")
