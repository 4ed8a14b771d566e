"""The whole transfer (Fig. 1.2) from a task file or dict, with its Monte Carlo."""

import json

import numpy as np
import pytest

import graspless
from conftest import assert_picture, assert_same_answer, stub_members


@pytest.fixture(scope="module")
def task(data):
    t = json.loads((data / "tasks" / "rectangle_transfer.json").read_text())
    t["part"] = str(data / "parts" / "rectangle.json")
    t["runs"] = 6
    return t


@pytest.fixture(scope="module")
def result(task):
    return graspless.run_transfer(task)


def test_nominal_run_reaches_the_goal(result, task):
    assert result.reached and result.status == "reached"
    assert result.position_error < 1e-3 and result.orientation_error < 1e-2
    goal = np.array(task["goal"])
    assert np.allclose(list(result.final_pose), goal, atol=1e-3)
    t = result.trajectory
    assert t.shape[1] == len(graspless.TRANSFER_COLUMNS) and not t.flags.owndata
    # The slide simulated from the delivered state ends where the planner says.
    assert np.allclose(t[-1, 1:4], list(result.final_pose), atol=1e-9)
    assert set(np.unique(t[:, 7])) == {0.0, 1.0}
    assert_picture(result._repr_svg_(), min_shapes=3)


def test_every_field_is_stubbed(result):
    public = {a for a in dir(result) if not a.startswith("_")}
    stubbed = {a for a in stub_members("TransferResult") if not a.startswith("_")}
    assert public == stubbed, public ^ stubbed


def test_monte_carlo_runs(result):
    runs = result.monte_carlo_runs
    assert runs.shape == (6, len(graspless.MONTE_CARLO_COLUMNS))
    spread = result.monte_carlo["position_error"]
    assert spread["max"] == pytest.approx(runs[:, 4].max(), rel=1e-12)
    assert result.thesis_monte_carlo_runs.shape[1] == 12


def test_answer_is_the_clis(result, task, tmp_path, cli):
    f = tmp_path / "task.json"
    f.write_text(json.dumps(task))
    code, theirs, _ = cli("run", f)
    assert code == 0
    assert_same_answer(result.to_dict(), theirs)
    again = graspless.run_transfer(f)
    assert again.final_pose == result.final_pose


def test_refusals(task, data):
    bad = dict(task, reach=-1.0)
    with pytest.raises(graspless.TransferError):
        graspless.run_transfer(bad)
    with pytest.raises(graspless.FileError):
        graspless.run_transfer(data / "tasks" / "missing.json")
    with pytest.raises(graspless.TransferError):
        graspless.run_transfer(dict(task, colour="red"))
    with pytest.raises(graspless.InputError):
        graspless.run_transfer(dict(task, reach=float("nan")))


def test_a_goal_at_the_start_is_refused_as_such(task, tmp_path, cli):
    # Turned or not, a goal at the start position is a TransferError naming it (the command
    # line's exit 2 and message), not an error about a release distance.
    for goal in [task["start"], [task["start"][0], task["start"][1], 1.0]]:
        at_start = dict(task, goal=goal, runs=0)
        with pytest.raises(graspless.TransferError,
                           match="the goal position is the start position") as e:
            graspless.run_transfer(at_start)
        f = tmp_path / "at-start.json"
        f.write_text(json.dumps(at_start))
        code, _, stderr = cli("run", f)
        assert code == 2 and stderr.strip() == f"graspless: {e.value}", stderr
