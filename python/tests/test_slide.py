"""Free slides and release planning (thesis ch. 4): closed forms a simulator must meet,
plans replayed by the simulator, the command line's form, zero-copy trajectories."""

import math

import numpy as np
import pytest

import graspless
from conftest import assert_picture, assert_same_answer

MU, G = 0.2, 9.8


@pytest.fixture(scope="module")
def disk():
    return graspless.Part.disk(0.03, areal_density=5.0, support=MU)


def test_a_translation_stops_after_v2_over_2_mu_g(disk):
    # Closed form (independent of the simulator): a pure translation decelerates at mu g.
    v = 0.6
    slide = graspless.simulate_slide(disk, (v, 0.0, 0.0))
    assert slide.final_pose.x == pytest.approx(v * v / (2 * MU * G), rel=1e-6)
    assert slide.travel_time == pytest.approx(v / (MU * G), rel=1e-6)
    t = slide.trajectory
    assert t.shape[1] == len(graspless.SLIDE_COLUMNS) == 8
    # Speed falls linearly in time: v(t) = v - mu g t.
    assert np.allclose(t[:, 4], v - MU * G * t[:, 0], atol=1e-6)
    assert t[-1, 4] == pytest.approx(0.0, abs=1e-9)


def test_plan_slide_inverts_the_closed_form(disk):
    d = 0.25
    plan = graspless.plan_slide(disk, goal=(d, 0.0, 0.0))
    assert plan.status == "converged" and plan.converged
    vx, vy, omega = plan.release_velocity
    assert vx == pytest.approx(math.sqrt(2 * MU * G * d), rel=1e-6)
    assert abs(vy) < 1e-9 and abs(omega) < 1e-6
    assert plan.start == graspless.Pose(0, 0, 0)


def test_plans_reach_their_goal_when_replayed(data):
    part = graspless.Part.from_file(data / "parts" / "rectangle.json")
    for goal, start in [((0.3, 0.1, 1.0), None), ((0.1, -0.2, -2.0), (0.05, 0.02, 0.3))]:
        plan = graspless.plan_slide(part, goal=goal, start=start)
        assert plan.converged, plan
        # Replayed by the simulator from the plan's release velocity alone.
        slide = graspless.simulate_slide(part, plan.release_velocity, start=plan.start)
        end = np.array(list(slide.final_pose))
        assert np.allclose(end, goal, atol=1e-6)
        assert np.allclose(plan.trajectory[-1, 1:4], goal, atol=1e-6)
        assert plan.trajectory[0, 1:4] == pytest.approx(list(plan.start))


def test_methods_and_options(data):
    part = graspless.Part.from_file(data / "parts" / "rectangle.json")
    for method in ["basic-shooting", "broyden", "line-search"]:
        plan = graspless.plan_slide(part, goal=(0.2, 0.05, 0.5), method=method)
        assert plan.method == method
        assert plan.goal_error.position < 1e-3
    plan = graspless.plan_slide(part, goal=(0.2, 0.05, 0.5 + 2 * math.pi), modulo_2pi=True,
                                record_history=True)
    assert plan.history.shape[1] == len(graspless.HISTORY_COLUMNS) and plan.history.shape[0] > 0
    with pytest.raises(graspless.InputError):
        graspless.plan_slide(part, goal=(0.2, 0, 0), method="newtonian")


def test_slide_answer_is_the_clis(data, cli):
    path = data / "parts" / "rectangle.json"
    part = graspless.Part.from_file(path)
    code, theirs, _ = cli("slide", "--part", path, "--goal", "0.3,0.1,1.0")
    assert code == 0
    assert_same_answer(graspless.plan_slide(part, goal=(0.3, 0.1, 1.0)).to_dict(), theirs)
    code, theirs, _ = cli("simulate-slide", "--part", path, "--velocity", "0.5,0.1,2",
                          "--mu", "0.2")
    assert code == 0
    ours = graspless.simulate_slide(part, (0.5, 0.1, 2.0), mu=0.2).to_dict()
    assert_same_answer(ours, theirs)


def test_trajectories_cross_without_copies(disk):
    plan = graspless.plan_slide(disk, goal=(0.3, 0.0, 2.0))
    t = plan.trajectory
    # The array's memory is the Rust vector's (no numpy-owned copy), and it is read-only.
    assert not t.flags.owndata and not t.flags.writeable and t.dtype == np.float64
    assert t is plan.trajectory  # built once
    with pytest.raises(ValueError):
        t[0, 0] = 1.0
    assert_picture(plan._repr_svg_(), min_shapes=4)  # start, path, rest: outline + axis


def test_refusals(disk):
    with pytest.raises(graspless.InputError, match="goal"):
        graspless.plan_slide(disk, goal=(float("nan"), 0, 0))
    with pytest.raises(graspless.InputError):
        graspless.plan_slide(disk, goal=(1, 2))
    with pytest.raises(graspless.InputError, match="overflows"):
        graspless.simulate_slide(disk, (1.7e308, 1.7e308, 0))
    with pytest.raises(graspless.GeometryError):
        graspless.plan_slide(disk, goal=(0.1, 0, 0), mu=-1.0)
    bare = graspless.Part.disk(0.03)
    with pytest.raises(graspless.InputError, match="no support"):
        graspless.plan_slide(bare, goal=(0.1, 0, 0))
    with pytest.raises(graspless.SlidingError):
        graspless.simulate_slide(disk, (2e6, 0, 0))


def test_plan_work_and_jacobian_are_the_answers(data):
    part = graspless.Part.from_file(data / "parts" / "rectangle.json")
    plan = graspless.plan_slide(part, goal=(0.3, 0.1, 1.0))
    answer = plan.to_dict()
    assert plan.work == answer["work"]
    assert plan.work["slides"] + plan.work["sensitivity_slides"] == plan.simulations
    j = plan.jacobian
    assert j.shape == (3, 3) and not j.flags.writeable
    assert np.array_equal(j, np.array(answer["jacobian"]))
    # The Jacobian predicts the simulator's answer to a small change of the release velocity
    # (central differences of two independent slides; the plan's Jacobian is accurate to its
    # last step, far below this step's 1e-4 relative error).
    v = np.array(list(plan.release_velocity))
    for k in range(3):
        dv = np.zeros(3)
        dv[k] = 1e-5 * max(abs(v[k]), 1.0)
        ends = [np.array(list(graspless.simulate_slide(part, tuple(v + s * dv)).final_pose))
                for s in (1.0, -1.0)]
        assert np.allclose((ends[0] - ends[1]) / (2 * dv[k]), j[:, k], rtol=1e-3, atol=1e-6), k
    # The thesis's methods do not form the Jacobian.
    thesis = graspless.plan_slide(part, goal=(0.3, 0.1, 1.0), method="basic-shooting")
    assert thesis.jacobian is None and thesis.to_dict()["jacobian"] is None
    assert thesis.work == thesis.to_dict()["work"]
