"""Type stubs of the compiled extension dtplan._dtplan (for editors and type checkers)."""
from os import PathLike
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike]
_States = Union[npt.ArrayLike, Sequence[int]]
_BeliefLike = Union["Belief", npt.ArrayLike, Mapping[int, float]]

class Error(ValueError):
    message: str
    file: str
    line: int
    column: int
    expected: str
    found: str
    hint: str

class ProgressReport:
    @property
    def stage(self) -> str: ...
    @property
    def iteration(self) -> int: ...
    @property
    def elapsed_s(self) -> float: ...
    @property
    def residual(self) -> float: ...
    @property
    def lower(self) -> float: ...
    @property
    def upper(self) -> float: ...
    @property
    def size(self) -> int: ...
    @property
    def backups(self) -> int: ...
    @property
    def points(self) -> int: ...

_Progress = Optional[Callable[[ProgressReport], Any]]

class _MdpTables:  # stub-only: the members SparseMdp and SparsePomdp share (neither derives from the other)
    num_states: int
    num_actions: int
    num_transitions: int
    discount: float
    rewards: npt.NDArray[np.float64]
    row_offsets: npt.NDArray[np.uint64]
    columns: npt.NDArray[np.uint32]
    probabilities: npt.NDArray[np.float64]
    initial_distribution: dict[int, float]
    initial_state: int
    state_names: list[str]
    action_names: list[str]
    source: str
    memory_bytes: int
    def transitions(self, s: int, a: int) -> tuple[npt.NDArray[np.uint32], npt.NDArray[np.float64]]: ...
    def reward(self, s: int, a: int) -> float: ...
    def check(self, tolerance: float = ...) -> list[str]: ...

class SparseMdp(_MdpTables):
    @staticmethod
    def from_arrays(transitions: Any, rewards: npt.ArrayLike, discount: float, initial: Optional[npt.ArrayLike] = ...,
                    state_names: Optional[Sequence[str]] = ..., action_names: Optional[Sequence[str]] = ...) -> "SparseMdp": ...

class SparsePomdp(_MdpTables):
    num_observations: int
    num_observation_entries: int
    observation_row_offsets: npt.NDArray[np.uint64]
    observation_columns: npt.NDArray[np.uint32]
    observation_probabilities: npt.NDArray[np.float64]
    observation_names: list[str]
    def as_mdp(self) -> SparseMdp: ...
    def observations(self, a: int, next_state: int) -> tuple[npt.NDArray[np.uint32], npt.NDArray[np.float64]]: ...
    @staticmethod
    def from_arrays(transitions: Any, rewards: npt.ArrayLike, observations: Any, discount: float,
                    initial: Optional[npt.ArrayLike] = ...) -> "SparsePomdp": ...

class SparseDtmc:
    num_states: int
    num_transitions: int
    labels: dict[str, npt.NDArray[np.bool_]]
    state_rewards: npt.NDArray[np.float64]
    reward_structures: dict[str, tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]]
    row_offsets: npt.NDArray[np.uint64]
    columns: npt.NDArray[np.uint32]
    probabilities: npt.NDArray[np.float64]
    initial_distribution: dict[int, float]
    def successors(self, s: int) -> tuple[npt.NDArray[np.uint32], npt.NDArray[np.float64]]: ...
    def transitions(self, s: int) -> tuple[npt.NDArray[np.uint32], npt.NDArray[np.float64]]: ...
    @staticmethod
    def from_arrays(matrix: Any, labels: Optional[Mapping[str, _States]] = ..., state_rewards: Optional[npt.ArrayLike] = ...,
                    initial: Optional[npt.ArrayLike] = ...) -> "SparseDtmc": ...

class InducedDtmc:
    num_states: int
    num_transitions: int
    labels: dict[str, npt.NDArray[np.bool_]]
    state_rewards: npt.NDArray[np.float64]
    policy: npt.NDArray[Any]
    def successors(self, s: int) -> tuple[npt.NDArray[np.uint32], npt.NDArray[np.float64]]: ...
    def add_label(self, name: str, states: _States) -> None: ...

_Model = Union[SparseMdp, SparsePomdp, SparseDtmc]
_Chain = Union[SparseDtmc, InducedDtmc]

def read_model(path: _Path, *, lab: Optional[_Path] = ..., srew: Sequence[_Path] = ..., trew: Sequence[_Path] = ...) -> _Model: ...
def write_model(model: Union[_Model, InducedDtmc], path: _Path, *, precision: int = ...) -> None: ...

class MdpSolution:
    status: str
    values: npt.NDArray[np.float64]
    policy: npt.NDArray[np.uint32]
    residual: float
    bound: float
    iterations: int
    time_s: float
    algorithm: str
    epsilon: float
    discount: float
    value_initial: float

class Belief:
    def __init__(self, probabilities: Union[npt.ArrayLike, Mapping[int, float]], num_states: Optional[int] = ...) -> None: ...
    states: npt.NDArray[np.uint32]
    probabilities: npt.NDArray[np.float64]
    def to_numpy(self, num_states: int) -> npt.NDArray[np.float64]: ...
    def __len__(self) -> int: ...

class AlphaVectorPolicy:
    def __init__(self, vectors: npt.ArrayLike, actions: npt.ArrayLike) -> None: ...
    def __len__(self) -> int: ...
    num_states: int
    vectors: npt.NDArray[np.float64]
    actions: npt.NDArray[np.uint32]
    def action(self, belief: _BeliefLike) -> int: ...
    def value(self, belief: _BeliefLike) -> float: ...
    def best(self, belief: _BeliefLike) -> int: ...

class PomdpSolution:
    status: str
    policy: AlphaVectorPolicy
    lower: float
    upper: float
    bound: float
    gap: float
    time_s: float
    iterations: int
    backups: int
    beliefs: int
    upper_points: int
    algorithm: str
    precision: float
    unrolled_states: int

def solve(model: Union[SparseMdp, SparsePomdp], *, algorithm: str = ..., epsilon: Optional[float] = ...,
          precision: Optional[float] = ..., discount: Optional[float] = ..., timeout: Optional[float] = ...,
          horizon: Optional[int] = ..., progress: _Progress = ..., progress_interval: float = ...) -> Any: ...

def initial_belief(pomdp: SparsePomdp) -> Belief: ...

class BeliefUpdater:
    def __init__(self, pomdp: SparsePomdp) -> None: ...
    def update(self, belief: _BeliefLike, action: int, observation: int) -> Belief: ...
    def observation_probability(self, belief: _BeliefLike, action: int, observation: int) -> float: ...
    def predict(self, belief: _BeliefLike, action: int) -> Belief: ...

def simulate(pomdp: SparsePomdp, policy: AlphaVectorPolicy, *, episodes: int = ..., horizon: int = ...,
             seed: int = ...) -> dict[str, Any]: ...
def evaluate(pomdp: SparsePomdp, policy: AlphaVectorPolicy, *, tolerance: float = ...,
             max_beliefs: int = ...) -> dict[str, Any]: ...
def read_policy(path: _Path) -> AlphaVectorPolicy: ...
def write_policy(policy: AlphaVectorPolicy, path: _Path, *, model: str = ..., precision: int = ...) -> None: ...

class CheckResult:
    value: float
    error_bound: float
    is_query: bool
    holds: bool
    undecided: bool
    undecided_states: int
    precision: float
    status: str
    iterations: int
    time_s: float
    num_states: int
    property: str
    method: str
    values: npt.NDArray[np.float64]
    lower: npt.NDArray[np.float64]
    upper: npt.NDArray[np.float64]
    satisfied: Optional[npt.NDArray[np.bool_]]

def induce(mdp: Union[SparseMdp, SparsePomdp], policy: Any, *, labels: Optional[Mapping[str, _States]] = ...,
           name_labels: bool = ...) -> InducedDtmc: ...
def check(dtmc: _Chain, property: str, *, precision: float = ..., min_precision: Optional[float] = ...,
          exact: bool = ..., max_iterations: Optional[int] = ...) -> CheckResult: ...

class Counterexample:
    status: str
    paths: list[tuple[float, npt.NDArray[np.uint32]]]
    mass: float
    threshold: float
    strict: bool
    probability: float
    probability_error: float
    violated: bool
    subsystem_states: Optional[npt.NDArray[np.uint32]]
    subsystem_probability: Optional[float]
    subsystem: Optional[SparseDtmc]

def counterexample(dtmc: _Chain, property: str, *, max_paths: int = ..., subsystem: bool = ...,
                   precision: float = ...) -> Counterexample: ...

class ConstrainedSolution:
    status: str
    policy: npt.NDArray[np.float64]
    feasible_policy: npt.NDArray[np.uint32]
    infeasible_policy: npt.NDArray[np.uint32]
    mixing_state: Optional[int]
    mixing_probability: float
    reward: float
    risk: float
    checked_risk: float
    checked_risk_error: float
    meets_epsilon: bool
    upper_bound: float
    min_risk: float
    time_s: float

def solve_constrained(mdp: Union[SparseMdp, SparsePomdp], unsafe: _States, *, epsilon: float = ...,
                      discount: Optional[float] = ..., precision: float = ...) -> ConstrainedSolution: ...
def min_risk(mdp: Union[SparseMdp, SparsePomdp], unsafe: _States, *, precision: float = ...) -> dict[str, Any]: ...

class SimulationResult:
    statistics: dict[str, Any]
    outcomes: dict[str, npt.NDArray[Any]]
    traces: dict[str, npt.NDArray[Any]]
    def __getitem__(self, key: str) -> Any: ...

class Task:
    @staticmethod
    def from_config(config: Union[_Path, Mapping[str, Any]]) -> "Task": ...
    name: str
    model: str
    protocol: str
    source: str
    num_states: int
    num_actions: int
    is_pomdp: bool
    def state_name(self, s: int) -> str: ...
    def action_name(self, a: int) -> str: ...
    def materialise(self, *, names: bool = ..., progress: _Progress = ..., progress_interval: float = ...) -> Union[SparseMdp, SparsePomdp]: ...
    def labels(self) -> dict[str, npt.NDArray[np.bool_]]: ...
    def simulate(self, policy: Any, *, episodes: int = ..., seed: int = ..., agent: str = ..., sigma_m: Optional[float] = ...,
                 mu_m: Optional[float] = ..., max_steps: int = ..., traces: int = ..., progress: _Progress = ...,
                 progress_interval: float = ...) -> SimulationResult: ...
