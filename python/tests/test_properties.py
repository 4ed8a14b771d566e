"""Arbitrary input thrown at the constructors and planners from Python: NaN, infinities,
huge and tiny values, wrong shapes and types. Every refusal is a typed ``graspless.Error``
(or a ``TypeError`` for an argument of the wrong Python type), never a panic or a crash."""

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import graspless

floats = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-10, max_value=10),
    st.sampled_from([0.0, -0.0, 1e-300, -1e-300, 1e300, -1e300, math.nan, math.inf]),
)
small = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)
vectors = st.lists(floats, min_size=0, max_size=5)
shapes = st.one_of(
    st.lists(st.lists(floats, min_size=0, max_size=4), min_size=0, max_size=8),
    st.lists(st.tuples(small, small), min_size=0, max_size=12),
    st.text(max_size=5),
    st.none(),
    floats,
)

SETTINGS = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def refused_properly(call):
    try:
        return call()
    except graspless.InternalError:
        raise
    except (graspless.Error, TypeError):
        return None


@SETTINGS
@given(shapes, st.one_of(st.none(), floats), st.one_of(st.none(), floats))
def test_part_from_vertices(vertices, rho, mu):
    part = refused_properly(lambda: graspless.Part.from_vertices(vertices, rho, support=mu))
    if part is not None:
        assert part.mass > 0 and math.isfinite(part.mass)
        assert part.inertia > 0 and math.isfinite(part.inertia)


@SETTINGS
@given(floats, floats, floats, st.one_of(st.none(), floats))
def test_disk_ellipse_support(r, a, b, g):
    refused_properly(lambda: graspless.Part.disk(r))
    refused_properly(lambda: graspless.Part.ellipse(a, b, rotation=r))
    refused_properly(lambda: graspless.Support(a) if g is None else graspless.Support(a, g))
    refused_properly(lambda: graspless.Part.from_dict({"disk": {"radius": r},
                                                       "areal_density": a}))


@SETTINGS
@given(vectors, vectors, floats, floats, floats)
def test_stable_push(goal, start, r, w, v):
    plan = refused_properly(lambda: graspless.plan_stable_push(
        goal, start, radius=r, omega=w, speed=v))
    if plan is not None:
        assert math.isfinite(plan.total_time)
        assert all(math.isfinite(x) for x in plan.final_pose)


DISK = graspless.Part.disk(0.03, areal_density=5.0, support=0.2)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(vectors, st.one_of(st.none(), vectors), st.one_of(st.none(), floats))
def test_slide_planner_and_simulator(goal, start, mu):
    plan = refused_properly(lambda: graspless.plan_slide(DISK, goal, start, mu=mu,
                                                         max_iterations=50))
    if plan is not None:
        assert plan.status in ("converged", "max_iterations", "diverged", "goal_unreachable")
    refused_properly(lambda: graspless.simulate_slide(DISK, goal, start, mu=mu))
    refused_properly(lambda: DISK.support_load(goal, mu=mu))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(shapes, floats, floats)
def test_pusher(path, radius, friction):
    refused_properly(lambda: graspless.push(DISK, path, finger_radius=radius,
                                            finger_friction=friction))
