"""graspless: nonprehensile (graspless) parts transfer in the plane, from Python.

Every planner and simulator of the graspless Rust workspace — parts and their support
friction, time-optimal stable pushing (thesis ch. 2), two-finger virtual-fence pushing with
its quasi-static referee (ch. 3), the quasi-static pusher, free sliding and release planning
(ch. 4), cooperative push control (ch. 5-6) and the whole transfer with its Monte Carlo
(Fig. 1.2) — called directly (nothing is re-implemented in Python).

Conventions: SI units, radians, CCW positive. A pose ``(x, y, theta)`` is the part's centre
of mass in the world frame and the turn of the part's own axes (those of its file); a start
pose that is not given is ``(0, 0, 0)``. Results are objects with attributes; ``to_dict()``
gives the command line's JSON form; trajectories and samples are read-only numpy arrays
whose columns are named by the ``*_COLUMNS`` constants. Errors derive from
``graspless.Error``. Long calls release the GIL, so a thread pool runs plans in parallel.

>>> import graspless
>>> part = graspless.Part.from_vertices([[0, 0], [0.06, 0], [0.06, 0.05], [0, 0.05]],
...                                     areal_density=36.45, support=0.11)
>>> plan = graspless.plan_slide(part, goal=(0.3, 0.1, 1.0))
>>> plan.status
'converged'
"""

from ._errors import (
    ControlError,
    Error,
    FenceError,
    FileError,
    GeometryError,
    InputError,
    InternalError,
    OutOfRangeError,
    PlanningError,
    PushError,
    SlidingError,
    StablePushError,
    TooMuchWorkError,
    TransferError,
)
from ._graspless import (
    CONTROL_COLUMNS,
    DEFAULT_GRAVITY,
    FENCE_COLUMNS,
    HISTORY_COLUMNS,
    MAX_OUTLINE_SAMPLES,
    MAX_TRAJECTORY_SAMPLES,
    MONTE_CARLO_COLUMNS,
    PUSH_COLUMNS,
    PUSH_MODES,
    SCENARIOS,
    SLIDE_COLUMNS,
    STABLE_PUSH_COLUMNS,
    TRANSFER_COLUMNS,
    ControlRun,
    FencePlan,
    GoalError,
    Part,
    Pose,
    PushResult,
    Slide,
    SlidePlan,
    StablePushPlan,
    Support,
    SupportLoad,
    TransferResult,
    Twist,
    Wrench,
    __version__,
    plan_fence_push,
    plan_slide,
    plan_stable_push,
    push,
    run_push_control,
    run_transfer,
    simulate_slide,
    support_load,
)

__all__ = [
    "CONTROL_COLUMNS",
    "ControlError",
    "ControlRun",
    "DEFAULT_GRAVITY",
    "Error",
    "FENCE_COLUMNS",
    "FenceError",
    "FencePlan",
    "FileError",
    "GeometryError",
    "GoalError",
    "HISTORY_COLUMNS",
    "InputError",
    "InternalError",
    "MAX_OUTLINE_SAMPLES",
    "MAX_TRAJECTORY_SAMPLES",
    "MONTE_CARLO_COLUMNS",
    "OutOfRangeError",
    "PUSH_COLUMNS",
    "PUSH_MODES",
    "Part",
    "PlanningError",
    "Pose",
    "PushError",
    "PushResult",
    "SCENARIOS",
    "SLIDE_COLUMNS",
    "STABLE_PUSH_COLUMNS",
    "Slide",
    "SlidePlan",
    "SlidingError",
    "StablePushError",
    "StablePushPlan",
    "Support",
    "SupportLoad",
    "TRANSFER_COLUMNS",
    "TooMuchWorkError",
    "TransferError",
    "TransferResult",
    "Twist",
    "Wrench",
    "__version__",
    "plan_fence_push",
    "plan_slide",
    "plan_stable_push",
    "push",
    "run_push_control",
    "run_transfer",
    "simulate_slide",
    "support_load",
]
