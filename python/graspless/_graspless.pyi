"""Type stubs of the graspless extension module (re-exported by ``graspless``).

Every call refuses work beyond a documented ceiling (``docs/cli.md``, "Work ceilings"; the
sample counts ``MAX_OUTLINE_SAMPLES`` and ``MAX_TRAJECTORY_SAMPLES`` below) with
``graspless.TooMuchWorkError``, never a silent clamp.
"""

import os
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_GRAVITY: float
# The most boundary samples of ``Part.outline`` (more raise ``TooMuchWorkError``).
MAX_OUTLINE_SAMPLES: int
# The most trajectory rows of ``plan_stable_push`` (more raise ``TooMuchWorkError``).
MAX_TRAJECTORY_SAMPLES: int
SCENARIOS: List[str]
SLIDE_COLUMNS: List[str]
HISTORY_COLUMNS: List[str]
STABLE_PUSH_COLUMNS: List[str]
FENCE_COLUMNS: List[str]
PUSH_COLUMNS: List[str]
PUSH_MODES: List[str]
CONTROL_COLUMNS: List[str]
TRANSFER_COLUMNS: List[str]
MONTE_CARLO_COLUMNS: List[str]

Array = npt.NDArray[np.float64]
PoseLike = Union["Pose", Sequence[float], Mapping[str, float], Array]
TwistLike = Union["Twist", Sequence[float], Mapping[str, float], Array]
PointsLike = Union[Sequence[Sequence[float]], Array]
SupportLike = Union["Support", Mapping[str, Any], float]
PathLike = Union[str, "os.PathLike[str]"]

class Pose:
    """A planar pose: centre of mass ``(x, y)`` (m, world frame) and ``theta`` (rad, CCW)."""
    x: float
    y: float
    theta: float
    def __init__(self, x: float, y: float, theta: float) -> None: ...
    def __iter__(self) -> Iterator[float]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> float: ...
    def to_dict(self) -> Dict[str, float]: ...

class Twist:
    """A planar twist: centre-of-mass velocity ``(vx, vy)`` (m/s) and spin ``omega`` (rad/s)."""
    vx: float
    vy: float
    omega: float
    def __init__(self, vx: float, vy: float, omega: float) -> None: ...
    def __iter__(self) -> Iterator[float]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> float: ...
    def to_dict(self) -> Dict[str, float]: ...

class Wrench:
    """A planar wrench: force ``(fx, fy)`` (N) and ``torque`` (N·m) about the centre of mass."""
    fx: float
    fy: float
    torque: float
    def __init__(self, fx: float, fy: float, torque: float) -> None: ...
    def __iter__(self) -> Iterator[float]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> float: ...
    def to_dict(self) -> Dict[str, float]: ...

class GoalError:
    """How far a plan ends from its goal."""
    position: float
    orientation: float
    modulo_turn: bool
    def within(self, position: float, orientation: float) -> bool: ...
    def to_dict(self) -> Dict[str, Any]: ...

class Support:
    """The support a part rests on: friction ``mu``, ``gravity`` (m/s²), optional pressure."""
    mu: float
    gravity: float
    def __init__(self, mu: float, gravity: float = 9.8) -> None: ...
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "Support": ...
    def with_mu(self, mu: float) -> "Support": ...
    def to_dict(self) -> Dict[str, Any]: ...

class SupportLoad:
    """The support's friction load on a moving part (``graspless support-load``)."""
    twist: Twist
    wrench: Wrench
    power: float
    support: Support
    def to_dict(self) -> Dict[str, Any]: ...

class Part:
    """A validated convex part with its density field (body frame at the centre of mass)."""
    mass: float
    com: Tuple[float, float]
    inertia: float
    radius: float
    name: Optional[str]
    support: Optional[Support]
    @staticmethod
    def from_file(path: PathLike) -> "Part": ...
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "Part": ...
    @staticmethod
    def from_json(text: str) -> "Part": ...
    @staticmethod
    def from_vertices(
        vertices: PointsLike,
        areal_density: Optional[float] = None,
        *,
        volumetric_density: Optional[float] = None,
        thickness: Optional[float] = None,
        arcs: Optional[Sequence[Mapping[str, float]]] = None,
        support: Optional[SupportLike] = None,
        name: Optional[str] = None,
    ) -> "Part": ...
    @staticmethod
    def disk(
        radius: float,
        areal_density: Optional[float] = None,
        *,
        center: Tuple[float, float] = (0.0, 0.0),
        volumetric_density: Optional[float] = None,
        thickness: Optional[float] = None,
        support: Optional[SupportLike] = None,
        name: Optional[str] = None,
    ) -> "Part": ...
    @staticmethod
    def ellipse(
        a: float,
        b: float,
        areal_density: Optional[float] = None,
        *,
        center: Tuple[float, float] = (0.0, 0.0),
        rotation: float = 0.0,
        volumetric_density: Optional[float] = None,
        thickness: Optional[float] = None,
        support: Optional[SupportLike] = None,
        name: Optional[str] = None,
    ) -> "Part": ...
    @staticmethod
    def from_samples(
        samples: PointsLike,
        areal_density: Optional[float] = None,
        *,
        volumetric_density: Optional[float] = None,
        thickness: Optional[float] = None,
        support: Optional[SupportLike] = None,
        name: Optional[str] = None,
    ) -> "Part": ...
    def with_support(self, support: SupportLike) -> "Part": ...
    def outline(self, n: int = 256) -> Array: ...
    def contains(self, point: Tuple[float, float]) -> bool: ...
    def properties(self, spacing: Optional[Tuple[float, float]] = None) -> Dict[str, Any]: ...
    def support_load(
        self,
        twist: TwistLike,
        *,
        mu: Optional[float] = None,
        gravity: Optional[float] = None,
        support: Optional[SupportLike] = None,
    ) -> SupportLoad: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def _repr_svg_(self) -> str: ...

class Slide:
    """A simulated free slide from release to rest; ``trajectory`` is ``(n, 8)`` (SLIDE_COLUMNS)."""
    start: Pose
    release_velocity: Twist
    final_pose: Pose
    travel_time: float
    final_motion: Dict[str, Any]
    stats: Dict[str, int]
    support: Support
    trajectory: Array
    def to_dict(self) -> Dict[str, Any]: ...
    def _repr_svg_(self) -> str: ...

class SlidePlan:
    """A release-velocity plan (thesis ch. 4); ``trajectory`` is ``(n, 8)`` (SLIDE_COLUMNS)."""
    status: str
    converged: bool
    method: str
    release_velocity: Twist
    travel_time: float
    final_pose: Pose
    goal_error: GoalError
    goal: Pose
    start: Pose
    iterations: int
    simulations: int
    work: Dict[str, int]
    jacobian: Optional[Array]
    initial_guess: Twist
    solve_time: float
    support: Support
    history: Array
    trajectory: Array
    def simulate(self) -> Slide: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def _repr_svg_(self) -> str: ...

class StablePushPlan:
    """A time-optimal R/P stable-push plan (thesis ch. 2); ``trajectory`` is ``(n, 4)``."""
    status: str
    optimal: bool
    sequence: str
    family: Optional[str]
    total_time: float
    final_pose: Pose
    goal: Pose
    start: Pose
    goal_error: GoalError
    switching_times: List[float]
    segments: List[Dict[str, Any]]
    candidates: List[Dict[str, Any]]
    trajectory: Array
    def pose_at(self, t: float) -> Pose: ...
    def motion_at(self, t: float) -> Optional[str]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def _repr_svg_(self) -> str: ...

class FencePlan:
    """A virtual-fence plan (thesis ch. 3) and its referee replay (``(n, 9)``, FENCE_COLUMNS)."""
    status: str
    reached: bool
    spacing: Tuple[float, float]
    sequence: str
    pushes: List[Dict[str, Any]]
    total_push_distance: float
    cost: float
    planned_final_pose: Pose
    final_pose: Pose
    goal_error: GoalError
    goal: Pose
    start: Pose
    all_pushes_complete: bool
    trajectory: Array
    def to_dict(self) -> Dict[str, Any]: ...
    def _repr_svg_(self) -> str: ...

class PushResult:
    """A quasi-static push; ``trajectory`` is ``(n, 7)`` (PUSH_COLUMNS, modes PUSH_MODES)."""
    start_pose: Pose
    final_pose: Pose
    first_contact: Optional[float]
    travel: float
    steps: int
    events: List[Dict[str, Any]]
    trajectory: Array
    def to_dict(self) -> Dict[str, Any]: ...
    def _repr_svg_(self) -> str: ...

class ControlRun:
    """A cooperative-pushing closed-loop run; summary fields are attributes."""
    tracked: bool
    samples: Array
    forces: Array
    scenario: str
    status: str
    rate: float
    ticks: int
    duration: float
    spectral_radius: float
    lowest_stable_rate: float
    max_position_error: float
    final_position_error: float
    max_orientation_error: float
    final_orientation_error: float
    max_normal_force: float
    peak_normal_force: List[float]
    max_cone_violation: float
    max_wrench_violation: float
    max_generalized_force: float
    saturated_ticks: int
    least_violation_ticks: int
    limited_ticks: int
    kept_pushing: List[bool]
    min_normal_force: List[float]
    mean_force_change: float
    max_force_change: float
    tracking_cost: float
    final_pose: Pose
    final_velocity: Twist
    gamma: float
    def _repr_svg_(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def __getattr__(self, name: str) -> Any: ...

class TransferResult:
    """A planned and run transfer (Fig. 1.2); answer fields are attributes."""
    reached: bool
    trajectory: Array
    monte_carlo_runs: Array
    thesis_monte_carlo_runs: Array
    status: str
    controller: str
    acceleration_stage: str
    release_pose: Pose
    release_velocity: Twist
    delivered_pose: Pose
    delivered_velocity: Twist
    release_distance: float
    release_orientation: str
    acceleration_time: float
    final_pose: Pose
    goal: Pose
    position_error: float
    orientation_error: float
    peak_force: Optional[float]
    pusher_peak_forces: List[float]
    max_force: float
    planned_net_force: float
    planned_net_torque: float
    slide_length: float
    thesis_choice: Optional[Dict[str, Any]]
    candidates: List[Dict[str, Any]]
    feedback: str
    mu: Optional[Dict[str, Any]]
    correction: Optional[Dict[str, Any]]
    sensed_run: Optional[Dict[str, Any]]
    stages: List[Dict[str, Any]]
    stage3: Optional[Dict[str, Any]]
    monte_carlo: Dict[str, Any]
    thesis_monte_carlo: Dict[str, Any]
    def to_dict(self) -> Dict[str, Any]: ...
    def __getattr__(self, name: str) -> Any: ...
    def _repr_svg_(self) -> str: ...

def support_load(
    part: Part,
    twist: TwistLike,
    *,
    mu: Optional[float] = None,
    gravity: Optional[float] = None,
    support: Optional[SupportLike] = None,
) -> SupportLoad: ...
def simulate_slide(
    part: Part,
    velocity: TwistLike,
    start: Optional[PoseLike] = None,
    *,
    mu: Optional[float] = None,
    gravity: Optional[float] = None,
    support: Optional[SupportLike] = None,
) -> Slide: ...
def plan_slide(
    part: Part,
    goal: PoseLike,
    start: Optional[PoseLike] = None,
    *,
    method: str = "trust-region",
    guess: Optional[TwistLike] = None,
    mu: Optional[float] = None,
    gravity: Optional[float] = None,
    support: Optional[SupportLike] = None,
    modulo_2pi: bool = False,
    max_iterations: int = 300,
    position_tolerance: float = 1e-9,
    angle_tolerance: float = 1e-9,
    record_history: bool = False,
) -> SlidePlan: ...
def plan_stable_push(
    goal: PoseLike,
    start: Optional[PoseLike] = None,
    *,
    radius: float = 1.0,
    omega: float = 1.0,
    speed: float = 1.0,
    samples: int = 200,
) -> StablePushPlan: ...
def plan_fence_push(
    part: Part,
    goal: PoseLike,
    start: Optional[PoseLike] = None,
    *,
    spacing: Optional[Tuple[float, float]] = None,
    finger_friction: float = 0.0,
    finger_radius: float = 0.0,
) -> FencePlan: ...
def push(
    part: Part,
    path: PointsLike,
    *,
    finger_radius: float = 0.0,
    finger_friction: float = 0.0,
    start: Optional[PoseLike] = None,
) -> PushResult: ...
def run_push_control(
    scenario: Union[str, PathLike, Mapping[str, Any]],
    *,
    gamma: Optional[float] = None,
    rate: Optional[float] = None,
    seed: Optional[int] = None,
    samples: bool = True,
) -> ControlRun: ...
def run_transfer(
    task: Union[PathLike, Mapping[str, Any]],
    *,
    base_dir: Optional[PathLike] = None,
) -> TransferResult: ...
def _rust_plan_slide_times(
    part: Part, goal: PoseLike, start: Optional[PoseLike] = None, repeats: int = 100
) -> List[float]: ...
