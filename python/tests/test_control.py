"""Cooperative push control (thesis ch. 5-6): closed-loop runs, samples, typed refusals."""

import json

import numpy as np
import pytest

import graspless
from conftest import assert_picture, assert_same_answer, stub_members


@pytest.fixture(scope="module")
def run():
    return graspless.run_push_control("ch5-two-agent", rate=500)


def test_ch5_two_agent_tracks(run):
    assert run.tracked and run.status in ("tracked", "saturated")
    assert run.ticks == 5000 and run.rate == 500
    assert run.final_position_error < 0.01
    assert isinstance(run.final_pose, graspless.Pose)
    assert "max_cone_violation" in dir(run)
    with pytest.raises(AttributeError):
        run.no_such_field


def test_every_field_is_stubbed(run):
    # The summary's fields are attributes through __getattr__: the stubs must list them all,
    # and list nothing else (gamma exists for H-infinity scenarios only).
    public = {a for a in dir(run) if not a.startswith("_")}
    stubbed = {a for a in stub_members("ControlRun") if not a.startswith("_")}
    assert public <= stubbed, public - stubbed
    assert stubbed - public <= {"gamma"}, stubbed - public


def test_samples_are_zero_copy_tables(run):
    s = run.samples
    assert s.shape[1] == len(graspless.CONTROL_COLUMNS) and s.shape[0] >= 1000
    assert not s.flags.owndata and not s.flags.writeable
    # The recorded pose follows the desired one at the end.
    assert np.hypot(s[-1, 1] - s[-1, 7], s[-1, 2] - s[-1, 8]) < 0.01
    assert run.forces.shape == (s.shape[0], 4)
    svg = assert_picture(run._repr_svg_(), min_shapes=6)  # 2 outlines + 2 axes + 2 paths
    assert len([e for e in svg.iter() if e.get("stroke-dasharray")]) == 1  # the desired path


def test_answer_is_the_clis(cli, run):
    code, theirs, _ = cli("push-control", "--scenario", "ch5-two-agent", "--rate", "500")
    assert code == 0
    assert_same_answer(run.to_dict(), theirs)


def test_scenario_dicts_and_files(data, tmp_path):
    text = (data / "scenarios" / "ch5-two-agent.json").read_text()
    scenario = json.loads(text)
    scenario["settings"] = dict(scenario.get("settings", {}), duration=1.0)
    a = graspless.run_push_control(scenario, rate=500, samples=False)
    assert a.ticks == 500 and a.samples.shape[0] == 0
    f = tmp_path / "s.json"
    f.write_text(json.dumps(scenario))
    b = graspless.run_push_control(f, rate=500, samples=False)
    assert b.final_pose == a.final_pose


def test_refusals_carry_the_cli_message(cli):
    with pytest.raises(graspless.ControlError) as e:
        graspless.run_push_control("ch6-three-agent", gamma=0.05, rate=1000)
    assert "lowest stable rate" in str(e.value)
    code, _, stderr = cli("push-control", "--scenario", "ch6-three-agent", "--gamma", "0.05",
                          "--rate", "1000")
    assert code == 2 and stderr.strip() == f"graspless: {e.value}"
    with pytest.raises(graspless.ControlError, match="unknown scenario"):
        graspless.run_push_control("ch9")
    with pytest.raises(graspless.FileError):
        graspless.run_push_control("/nonexistent/scenario.json")
    with pytest.raises(graspless.InputError):
        graspless.run_push_control("ch5-two-agent", rate=float("nan"))
