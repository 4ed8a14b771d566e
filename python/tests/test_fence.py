"""Virtual-fence plans (thesis ch. 3) replayed in the quasi-static referee."""

import math

import numpy as np
import pytest

import graspless
from conftest import assert_picture, assert_same_answer

GOAL = (-0.2, 0.25, 2.9845130209103035)


@pytest.fixture(scope="module")
def triangle(data):
    return graspless.Part.from_file(data / "parts" / "ch3_triangle.json")


@pytest.fixture(scope="module")
def plan(triangle):
    return graspless.plan_fence_push(triangle, goal=GOAL, spacing=(0.06, 0.0))


def test_thesis_goal_is_reached_in_the_referee(plan):
    assert plan.status == "planned" and plan.reached and plan.all_pushes_complete
    assert plan.goal_error.position < 1e-3 and plan.goal_error.orientation < 1e-2
    assert plan.spacing == (0.06, 0.0)
    assert len(plan.pushes) > 0 and plan.total_push_distance > 0
    assert {p["kind"] for p in plan.pushes} <= {"equilibrium", "non_equilibrium"}


def test_replay_table(plan):
    t = plan.trajectory
    assert t.shape[1] == len(graspless.FENCE_COLUMNS) and not t.flags.owndata
    assert np.allclose(t[-1, 2:5], list(plan.final_pose), atol=1e-12)
    assert int(t[-1, 0]) == len(plan.pushes) - 1
    # The fingers keep the spacing: |A2 - A1| = |(x_a2, y_a2)|.
    gap = np.hypot(t[:, 7] - t[:, 5], t[:, 8] - t[:, 6])
    assert np.allclose(gap, 0.06, atol=1e-12)
    assert_picture(plan._repr_svg_(), min_shapes=3)


def test_answer_is_the_clis(data, plan, cli):
    code, theirs, _ = cli("fence-push", "--part", data / "parts" / "ch3_triangle.json",
                          "--goal", ",".join(map(str, GOAL)), "--spacing", "0.06,0")
    assert code == 0
    assert_same_answer(plan.to_dict(), theirs)


def test_default_spacing_and_refusals(triangle):
    p = graspless.plan_fence_push(triangle, goal=(0.05, 0.1, 0.5))
    assert p.spacing[0] > 0 and p.spacing[1] == 0.0
    with pytest.raises(graspless.GeometryError):
        graspless.plan_fence_push(triangle, goal=(0, 0, 0), spacing=(-1.0, 0.0))
    with pytest.raises(graspless.InputError):
        graspless.plan_fence_push(triangle, goal=(0, 0, math.nan))
    with pytest.raises(graspless.Error):
        graspless.plan_fence_push(triangle, goal=(0, 0, 0), finger_friction=-1.0)
