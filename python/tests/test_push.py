"""The quasi-static pusher: a known answer and the command line's form."""

import numpy as np
import pytest

import graspless
from conftest import assert_picture, assert_same_answer


def test_mid_side_push_translates():
    # A 90 x 60 mm plate pushed 5 cm at the middle of its long side translates by the
    # finger's travel after contact (the crate's documented known answer).
    plate = graspless.Part.from_vertices(
        [[-0.045, -0.03], [0.045, -0.03], [0.045, 0.03], [-0.045, 0.03]],
        areal_density=10.0, support=0.3)
    run = graspless.push(plate, [[0.0, -0.05], [0.0, 0.0]], finger_radius=0.00475,
                         finger_friction=0.25)
    moved = 0.05 - (0.05 - 0.03 - 0.00475)
    assert run.final_pose.y == pytest.approx(moved, abs=1e-8)
    assert abs(run.final_pose.theta) < 1e-9 and abs(run.final_pose.x) < 1e-9
    assert run.first_contact == pytest.approx(0.05 - 0.03 - 0.00475, abs=1e-6)
    t = run.trajectory
    assert t.shape == (run.steps + 1, len(graspless.PUSH_COLUMNS)) and not t.flags.owndata
    assert t[0, 0] == 0.0 and t[-1, 0] == pytest.approx(0.05)  # travel along the path
    assert np.allclose(t[-1, 1:4], list(run.final_pose), atol=1e-12)
    modes = {graspless.PUSH_MODES[int(m)] for m in t[:, 4]}
    assert modes <= {"separate", "stick"}
    assert run.events[0]["made"] is True
    svg = assert_picture(run._repr_svg_(), min_shapes=5)  # 2 outlines + 2 axes + 2 paths
    dashed = [e for e in svg.iter() if e.get("stroke-dasharray")]
    assert len(dashed) == 1  # the finger's path


def test_answer_is_the_clis(data, cli):
    path = data / "parts" / "ch3_triangle.json"
    part = graspless.Part.from_file(path)
    code, theirs, _ = cli("push", "--part", path, "--pusher", "0.01,-0.05:0.01,0.05")
    assert code == 0
    assert_same_answer(graspless.push(part, [[0.01, -0.05], [0.01, 0.05]]).to_dict(), theirs)


def test_refusals(data):
    part = graspless.Part.from_file(data / "parts" / "ch3_triangle.json")
    with pytest.raises(graspless.InputError):
        graspless.push(part, [[0.0, 0.0]])
    with pytest.raises(graspless.InputError):
        graspless.push(part, np.zeros((10_001, 2)))
    with pytest.raises(graspless.PushError):
        graspless.push(part, [[0, 0], [1, 0]], finger_radius=-0.01)
