"""dtplan: decision-theoretic planning with verified safety, from Python.

The C++ library's models, solvers, checker and simulator (the extension ``dtplan._dtplan``),
with numpy arrays in and out::

    import dtplan
    m = dtplan.read_model("tiger.pomdp")
    r = dtplan.solve(m, algorithm="sarsop", precision=1e-3)   # r.lower, r.upper, r.policy

Errors of the library are raised as ``dtplan.Error`` (a ``ValueError``) with its message.
"""
from ._dtplan import (
    AlphaVectorPolicy,
    Belief,
    BeliefUpdater,
    CheckResult,
    ConstrainedSolution,
    Counterexample,
    Error,
    InducedDtmc,
    MdpSolution,
    PomdpSolution,
    ProgressReport,
    SimulationResult,
    SparseDtmc,
    SparseMdp,
    SparsePomdp,
    Task,
    check,
    counterexample,
    evaluate,
    induce,
    initial_belief,
    min_risk,
    read_model,
    read_policy,
    simulate,
    solve,
    solve_constrained,
    write_model,
    write_policy,
)
from ._convert import dtmc_from_arrays, mdp_from_arrays, pomdp_from_arrays, transition_matrix

__version__ = "0.1.0"

# Constructors from numpy / scipy.sparse, as class methods of the models they build.
SparseMdp.from_arrays = staticmethod(mdp_from_arrays)
SparsePomdp.from_arrays = staticmethod(pomdp_from_arrays)
SparseDtmc.from_arrays = staticmethod(dtmc_from_arrays)


def update(pomdp, belief, action, observation):
    """tau(b, a, o) on ``pomdp`` (for many updates, keep one ``BeliefUpdater(pomdp)``)."""
    return BeliefUpdater(pomdp).update(belief, action, observation)


__all__ = [name for name in dir() if not name.startswith("_")]
