"""Parts, supports and the support load: known answers, file/dict/vertex round trips, the
command line's form, and typed refusals."""

import math

import numpy as np
import pytest

import graspless
from conftest import assert_picture, assert_same_answer

SQUARE = [[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]]


def test_square_mass_properties_closed_form():
    part = graspless.Part.from_vertices(SQUARE, areal_density=2.0)
    m = 2.0 * 0.1 * 0.1
    assert part.mass == pytest.approx(m, rel=1e-12)
    assert part.com == pytest.approx((0.05, 0.05), rel=1e-12)
    # A square plate about its centre: m (a^2 + a^2) / 12.
    assert part.inertia == pytest.approx(m * 2 * 0.1**2 / 12, rel=1e-9)


def test_disk_and_ellipse_closed_forms():
    disk = graspless.Part.disk(0.05, areal_density=3.0)
    m = 3.0 * math.pi * 0.05**2
    assert disk.mass == pytest.approx(m, rel=1e-6)
    assert disk.inertia == pytest.approx(m * 0.05**2 / 2, rel=1e-6)
    ell = graspless.Part.ellipse(0.08, 0.03, areal_density=1.0, rotation=0.4)
    m = math.pi * 0.08 * 0.03
    assert ell.mass == pytest.approx(m, rel=1e-6)
    assert ell.inertia == pytest.approx(m * (0.08**2 + 0.03**2) / 4, rel=1e-6)


def test_volumetric_density_and_arcs(data):
    part = graspless.Part.from_file(data / "parts" / "curved.json")
    again = graspless.Part.from_vertices(
        [[0.0, 0.0], [0.083577, 0.041244], [0.072913, 0.062855], [-0.010665, 0.021612]],
        volumetric_density=2700.0,
        thickness=0.0135,
        arcs=[{"edge": 2, "radius": 0.0932}],
    )
    assert again.mass == pytest.approx(part.mass, rel=1e-12)
    assert again.inertia == pytest.approx(part.inertia, rel=1e-12)


def test_file_dict_round_trip(data):
    part = graspless.Part.from_file(data / "parts" / "rectangle.json")
    assert part.name == "rectangle"
    assert part.support.mu == pytest.approx(0.11)
    back = graspless.Part.from_dict(part.to_dict())
    assert back.mass == part.mass and back.inertia == part.inertia and back.com == part.com
    assert graspless.Part.from_json('{"disk": {"radius": 0.1}, "areal_density": 1}').mass > 0


def test_properties_are_the_cli_answer(data, cli):
    path = data / "parts" / "ch3_triangle.json"
    part = graspless.Part.from_file(path)
    code, theirs, _ = cli("part", path, "--spacing", "0.06,0")
    assert code == 0
    assert_same_answer(part.properties(spacing=(0.06, 0.0)), theirs)


def test_support_load_of_a_translation_is_coulomb():
    part = graspless.Part.from_vertices(SQUARE, areal_density=2.0, support=0.3)
    load = part.support_load((0.2, 0.0, 0.0))
    weight = part.mass * graspless.DEFAULT_GRAVITY
    assert load.wrench.fx == pytest.approx(-0.3 * weight, rel=1e-9)
    assert abs(load.wrench.fy) < 1e-12 and abs(load.wrench.torque) < 1e-12
    assert load.power == pytest.approx(0.3 * weight * 0.2, rel=1e-9)
    other = graspless.support_load(part, graspless.Twist(0.2, 0, 0), mu=0.6, gravity=10.0)
    assert other.wrench.fx == pytest.approx(-0.6 * part.mass * 10.0, rel=1e-9)
    assert other.support.mu == 0.6 and other.support.gravity == 10.0


def test_support_load_is_the_cli_answer(data, cli):
    path = data / "parts" / "ch3_triangle.json"
    ours = graspless.Part.from_file(path).support_load((0.1, 0, 2), mu=0.3).to_dict()
    code, theirs, _ = cli("support-load", path, "--twist", "0.1,0,2", "--mu", "0.3")
    assert code == 0
    assert_same_answer(ours, theirs)


def test_outline_and_picture():
    part = graspless.Part.disk(0.05)
    outline = part.outline(64)
    assert outline.shape[1] == 2 and outline.shape[0] >= 64
    assert np.allclose(np.hypot(outline[:, 0], outline[:, 1]), 0.05, rtol=1e-9)
    assert not outline.flags.writeable
    assert part.contains((0.0, 0.0)) and not part.contains((0.06, 0.0))
    assert_picture(part._repr_svg_())


def test_poses_twists_unpack_and_convert():
    p = graspless.Pose(1.0, 2.0, 0.5)
    x, y, th = p
    assert (x, y, th) == (1.0, 2.0, 0.5) and p[-1] == 0.5 and len(p) == 3
    assert np.asarray(p).tolist() == [1.0, 2.0, 0.5]
    assert p.to_dict() == {"x": 1.0, "y": 2.0, "theta": 0.5}
    assert graspless.Pose(1, 2, 0.5) == p and hash(graspless.Pose(1, 2, 0.5)) == hash(p)
    assert graspless.Twist(1, 2, 3).omega == 3.0


@pytest.mark.parametrize(
    "vertices, kind",
    [
        ([[0, 0], [1, 0]], graspless.GeometryError),  # too few vertices
        ([[0, 0], [1, 0], [0, 1], [1, 1]], graspless.GeometryError),  # not convex
        ([[0, 0], [1, 0], [2, 0]], graspless.GeometryError),  # degenerate
        ([[0, 0], [1, float("nan")], [0, 1]], graspless.InputError),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], graspless.InputError),  # bad shape
        (np.zeros((3, 3)), graspless.InputError),
        ("square", graspless.InputError),
    ],
)
def test_bad_vertices_are_typed_errors(vertices, kind):
    with pytest.raises(kind):
        graspless.Part.from_vertices(vertices)


def test_bad_files_dicts_and_supports(tmp_path):
    with pytest.raises(graspless.FileError) as e:
        graspless.Part.from_file(tmp_path / "missing.json")
    assert isinstance(e.value, OSError) and "cannot read" in str(e.value)
    bad = tmp_path / "bad.json"
    bad.write_text('{"polygon": [[0, 0], [1, 0]], "areal_density": 1}')
    with pytest.raises(graspless.GeometryError, match="invalid part file"):
        graspless.Part.from_file(bad)
    with pytest.raises(graspless.GeometryError):
        graspless.Part.from_dict({"polygon": [[0, 0], [1, 0], [0, 1]], "colour": "red"})
    with pytest.raises(graspless.InputError):
        graspless.Part.from_dict({"disk": {"radius": float("inf")}, "areal_density": 1})
    with pytest.raises(graspless.GeometryError):
        graspless.Part.disk(-1.0)
    with pytest.raises(graspless.GeometryError):
        graspless.Support(-0.1)
    with pytest.raises(graspless.GeometryError):
        graspless.Support(0.3, gravity=0.0)
    assert isinstance(graspless.GeometryError("x"), ValueError)


def test_error_messages_are_the_clis(tmp_path, cli):
    bad = tmp_path / "bad.json"
    bad.write_text('{"polygon": [[0, 0], [1, 0], [0, 1], [1, 1]], "areal_density": 1}')
    code, _, stderr = cli("part", bad)
    assert code == 2
    with pytest.raises(graspless.GeometryError) as e:
        graspless.Part.from_file(bad)
    assert stderr.strip() == f"graspless: {e.value}"
