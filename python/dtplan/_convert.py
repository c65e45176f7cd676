"""numpy / scipy.sparse matrices to and from the library's tables.

The library's builders (sparse_mdp_builder, sparse_pomdp_builder, sparse_dtmc_builder) do the
validation: indices in range, probabilities in [0, 1], every row summing to one (the first row
that does not is named in the error). Here the matrices only become coordinate arrays.
"""
import numpy as np

from . import _dtplan


def _coo(matrix, shape, what):
    """(rows, columns, values) of a dense array or a scipy.sparse matrix of the given shape."""
    if hasattr(matrix, "tocoo"):  # scipy.sparse, without importing scipy when it is not used
        c = matrix.tocoo()
        if tuple(c.shape) != tuple(shape):
            raise _dtplan.Error(f"{what} has the wrong shape: expected {tuple(shape)}, found {tuple(c.shape)}")
        keep = c.data != 0
        return c.row[keep], c.col[keep], np.asarray(c.data[keep], dtype=float)
    a = np.asarray(matrix, dtype=float)
    if a.shape != tuple(shape):
        raise _dtplan.Error(f"{what} has the wrong shape: expected {tuple(shape)}, found {a.shape}")
    rows, cols = np.nonzero(a)
    return rows, cols, a[rows, cols]


def _per_action(transitions, num_actions, num_states, what):
    """T as a (A, S, S) array or a sequence of A (S, S) matrices -> coordinate arrays (s, a, s', p)."""
    s_all, a_all, t_all, p_all = [], [], [], []
    for a in range(num_actions):
        rows, cols, vals = _coo(transitions[a], (num_states, num_states), f"{what}[{a}]")
        s_all.append(rows)
        a_all.append(np.full(len(rows), a))
        t_all.append(cols)
        p_all.append(vals)
    cat = lambda xs, dtype: np.concatenate(xs).astype(dtype) if xs else np.zeros(0, dtype)
    return cat(s_all, np.int64), cat(a_all, np.int64), cat(t_all, np.int64), cat(p_all, float)


def _shape_of_transitions(transitions):
    num_actions = len(transitions)
    if num_actions == 0:
        raise _dtplan.Error("transitions: expected at least one action")
    return num_actions, transitions[0].shape[0]


def mdp_from_arrays(transitions, rewards, discount, initial=None, state_names=None, action_names=None):
    """A SparseMdp from T and R.

    transitions: T[a][s, s'] as a (A, S, S) numpy array or a sequence of A (S, S) matrices
    (numpy or scipy.sparse); rewards: R[s, a], shape (S, A); discount in (0, 1];
    initial: the start distribution (S,), default state 0.
    """
    num_actions, num_states = _shape_of_transitions(transitions)
    s, a, t, p = _per_action(transitions, num_actions, num_states, "transitions")
    return _dtplan._mdp_from_coo(num_states, num_actions, s, a, t, p, np.asarray(rewards, dtype=float).reshape(-1),
                                 float(discount), initial, state_names, action_names)


def pomdp_from_arrays(transitions, rewards, observations, discount, initial=None):
    """A SparsePomdp from T, R and O.

    observations: O[a][s', o] as a (A, S, O) array or a sequence of A (S, O) matrices;
    initial: the start belief (S,), default uniform (as in Cassandra's format).
    """
    num_actions, num_states = _shape_of_transitions(transitions)
    s, a, t, p = _per_action(transitions, num_actions, num_states, "transitions")
    num_observations = observations[0].shape[1]
    oa, onext, obs, op = [], [], [], []
    for act in range(num_actions):
        rows, cols, vals = _coo(observations[act], (num_states, num_observations), f"observations[{act}]")
        oa.append(np.full(len(rows), act))
        onext.append(rows)
        obs.append(cols)
        op.append(vals)
    cat = lambda xs, dtype: np.concatenate(xs).astype(dtype)
    return _dtplan._pomdp_from_coo(num_states, num_actions, num_observations, s, a, t, p,
                                   np.asarray(rewards, dtype=float).reshape(-1), cat(oa, np.int64),
                                   cat(onext, np.int64), cat(obs, np.int64), cat(op, float), float(discount), initial)


def dtmc_from_arrays(matrix, labels=None, state_rewards=None, initial=None):
    """A SparseDtmc from P[s, s'] (numpy or scipy.sparse), labels {name: bool mask or indices},
    optional state rewards (S,) and start distribution (S,) (default: the "init" label, else state 0)."""
    num_states = matrix.shape[0]
    rows, cols, vals = _coo(matrix, (num_states, num_states), "the transition matrix")
    return _dtplan._dtmc_from_coo(num_states, rows.astype(np.int64), cols.astype(np.int64), vals,
                                  dict(labels or {}), state_rewards, initial)


def transition_matrix(model):
    """T (or P for a DTMC) as a scipy.sparse.csr_matrix over the model's own CSR arrays (no copy of
    the indices' meaning: rows are s*num_actions + a for an MDP or POMDP, s for a DTMC)."""
    import scipy.sparse

    if isinstance(model, _dtplan.SparseDtmc):
        shape = (model.num_states, model.num_states)
    else:
        shape = (model.num_states * model.num_actions, model.num_states)
    return scipy.sparse.csr_matrix((model.probabilities, model.columns, model.row_offsets), shape=shape)
