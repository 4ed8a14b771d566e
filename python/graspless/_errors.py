"""The exception hierarchy of graspless: every error the package raises is a ``graspless.Error``.

Each Rust crate's typed error maps to one class; the message is the one the command line
prints after ``graspless:`` (one line). Refused *input* also derives from ``ValueError`` (or
``OSError`` for files), so ordinary ``except ValueError`` code catches it too.
"""


class Error(Exception):
    """Base class of every graspless error."""


class InputError(Error, ValueError):
    """An argument the bindings refuse before any work: a vector of the wrong length or
    shape, a non-finite number, an unknown name (the command line's malformed arguments)."""


class FileError(Error, OSError):
    """A part, scenario or task file that cannot be read."""


class GeometryError(Error, ValueError):
    """graspless-geometry refused a part, a support model or a finger spacing (non-convex
    or degenerate outline, non-positive density, friction or gravity, ...)."""


class PlanningError(Error):
    """A planner refused the task (invalid request, unreachable goal, solver fault)."""


class StablePushError(PlanningError, ValueError):
    """The ch. 2 stable-push planner refused the task (non-finite pose, bad primitives,
    a plan beyond f64)."""


class FenceError(PlanningError):
    """The ch. 3 virtual-fence planner or its quasi-static referee refused the task."""


class SlidingError(PlanningError):
    """The ch. 4 sliding simulator or release planner refused the task."""


class TransferError(PlanningError):
    """The whole-transfer planner refused the task (no feasible release within reach,
    pushers that cannot give the acceleration, a bad task)."""


class PushError(Error):
    """The quasi-static pusher refused or failed the push (bad path or finger, the work
    ceiling, a solver fault)."""


class ControlError(Error):
    """Cooperative control refused the scenario, the design or the closed loop (a rate that
    cannot hold the design, an unknown scenario, ...)."""


class TooMuchWorkError(InputError):
    """The call asks for more work than a documented ceiling (the command line's exit code
    3; the ceilings are listed in ``docs/cli.md``, "Work ceilings"): closed-loop ticks,
    push steps or path points, transfer Monte Carlo runs or reach, the finger radius of a
    fence plan, the turn of an exact slide goal, ``Part.outline``'s ``n`` above
    ``MAX_OUTLINE_SAMPLES``, ``plan_stable_push``'s ``samples`` above
    ``MAX_TRAJECTORY_SAMPLES``. Whichever crate refused it; refused before any work, so it
    is an ``InputError`` (and a ``ValueError``)."""


class OutOfRangeError(Error, ArithmeticError):
    """The answer would hold a non-finite number: the inputs are beyond what f64 resolves
    for this call (the command line refuses the same inputs)."""


class InternalError(Error):
    """A bug: the Rust code panicked. The interpreter survives; please report it."""


__all__ = [
    "Error",
    "InputError",
    "FileError",
    "GeometryError",
    "PlanningError",
    "StablePushError",
    "FenceError",
    "SlidingError",
    "TransferError",
    "PushError",
    "ControlError",
    "TooMuchWorkError",
    "OutOfRangeError",
    "InternalError",
]

# Shown as graspless.<Name> in tracebacks.
for _name in __all__:
    globals()[_name].__module__ = "graspless"
del _name
