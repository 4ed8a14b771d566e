"""Time-optimal stable pushing (thesis ch. 2), checked by integrating the switched system
(2.52) here, independently of the planner's closed forms."""

import math

import numpy as np
import pytest

import graspless
from conftest import assert_picture, assert_same_answer


def integrate(plan, r, w, v, steps_per_second=2000):
    """RK4 of q' = u1 (-r w sin th, r w cos th, w) + (1 - u1) v (-sin th, cos th, 0)."""
    q = np.array(list(plan.start), dtype=float)

    def f(q, motion):
        th = q[2]
        if motion == "R":
            return np.array([-r * w * math.sin(th), r * w * math.cos(th), w])
        return np.array([-v * math.sin(th), v * math.cos(th), 0.0])

    for seg in plan.segments:
        n = max(1, int(seg["duration"] * steps_per_second))
        h = seg["duration"] / n
        for _ in range(n):
            k1 = f(q, seg["motion"])
            k2 = f(q + h / 2 * k1, seg["motion"])
            k3 = f(q + h / 2 * k2, seg["motion"])
            k4 = f(q + h * k3, seg["motion"])
            q = q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return q


def test_thesis_first_example():
    plan = graspless.plan_stable_push(goal=(5, 0, 1.5 * math.pi))
    assert plan.sequence == "PRP" and plan.family == "PRP" and plan.optimal
    assert plan.total_time == pytest.approx(11.712, abs=1e-3)
    assert np.allclose(list(plan.pose_at(1.0)), [0, 1, 0], atol=1e-12)
    assert plan.motion_at(0.5) == "P"
    assert [c["sequence"] for c in plan.candidates][0] == "RPR"


@pytest.mark.parametrize(
    "goal, start, prims",
    [
        ((5, 0, 1.5 * math.pi), None, (1, 1, 1)),
        ((0.2, 0.4, -2.0), (1.0, -0.5, 0.3), (0.15, 2.0, 0.1)),
        ((-1.0, -2.0, 0.7), (0.3, 0.1, -1.0), (0.5, 1.5, 0.4)),
    ],
)
def test_plans_reach_the_goal_when_integrated(goal, start, prims):
    r, w, v = prims
    plan = graspless.plan_stable_push(goal=goal, start=start, radius=r, omega=w, speed=v)
    end = integrate(plan, r, w, v)
    assert math.hypot(end[0] - goal[0], end[1] - goal[1]) < 1e-6
    dth = (end[2] - goal[2] + math.pi) % (2 * math.pi) - math.pi
    assert abs(dth) < 1e-6
    t = plan.trajectory
    assert t.shape == (201, 4) and not t.flags.owndata
    assert t[-1, 0] == pytest.approx(plan.total_time)


def test_answer_is_the_clis(cli):
    code, theirs, _ = cli("stable-push", "--goal", "5,0,4.71238898038469", "--radius", "0.5")
    assert code == 0
    ours = graspless.plan_stable_push(goal=(5, 0, 4.71238898038469), radius=0.5).to_dict()
    assert_same_answer(ours, theirs)


def test_refusals_carry_the_cli_message(cli):
    with pytest.raises(graspless.StablePushError) as e:
        graspless.plan_stable_push(goal=(1, 1, 1), radius=-1.0)
    code, _, stderr = cli("stable-push", "--goal", "1,1,1", "--radius", "-1")
    assert code == 2 and stderr.strip() == f"graspless: {e.value}"
    with pytest.raises(graspless.Error) as e:
        graspless.plan_stable_push(goal=(1e300, 0, 1))
    code, _, stderr = cli("stable-push", "--goal", "1e300,0,1")
    assert code == 2 and stderr.strip() == f"graspless: {e.value}"
    assert_picture(graspless.plan_stable_push(goal=(1, 2, 3))._repr_svg_())
