"""Shared fixtures: the repository's data files and, when built, the command-line binary
(``GRASPLESS_CLI``, default ``target/debug/graspless``) the answers are compared with."""

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "docs" / "data"


def cli_path():
    explicit = os.environ.get("GRASPLESS_CLI")
    if explicit:
        return Path(explicit)
    return REPO / "target" / "debug" / "graspless"


@pytest.fixture(scope="session")
def data():
    return DATA


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI: ``cli(args) -> (code, parsed stdout or None, stderr)``. Skips where the
    binary is not built, except when ``GRASPLESS_CLI`` names it (CI): then it must exist."""
    path = cli_path()
    if not path.exists():
        if os.environ.get("GRASPLESS_CLI"):
            pytest.fail(f"GRASPLESS_CLI={path} does not exist")
        pytest.skip("the graspless CLI is not built (cargo build -p graspless-cli)")

    def run(*args):
        out = subprocess.run(
            [str(path), *map(str, args)], capture_output=True, text=True, timeout=600
        )
        parsed = json.loads(out.stdout) if out.stdout.strip() else None
        return out.returncode, parsed, out.stderr

    return run


def assert_same_answer(ours, theirs, path="", skip=("solve_time",), rel=1e-9, abs_=1e-12):
    """Recursively equal JSON answers (numbers to ``rel``/``abs_``), ignoring wall times."""
    if isinstance(theirs, dict):
        assert isinstance(ours, dict), path
        assert set(ours) == set(theirs), (path, set(ours) ^ set(theirs))
        for k in theirs:
            if k in skip:
                continue
            assert_same_answer(ours[k], theirs[k], f"{path}.{k}", skip, rel, abs_)
    elif isinstance(theirs, list):
        assert isinstance(ours, list) and len(ours) == len(theirs), path
        for i, (a, b) in enumerate(zip(ours, theirs)):
            assert_same_answer(a, b, f"{path}[{i}]", skip, rel, abs_)
    elif isinstance(theirs, float) or isinstance(ours, float):
        assert ours == pytest.approx(theirs, rel=rel, abs=abs_), path
    else:
        assert ours == theirs, path


def assert_picture(svg, min_shapes=1):
    """A notebook picture: well-formed SVG, every placeholder filled, stroke widths positive
    and finite, and at least ``min_shapes`` outlines or paths drawn."""
    import math
    import xml.etree.ElementTree as ET

    assert svg.startswith("<svg") and "{" not in svg, svg[:200]
    root = ET.fromstring(svg)
    ns = "{http://www.w3.org/2000/svg}"
    shapes = [e for e in root.iter() if e.tag in (ns + "polygon", ns + "polyline")]
    assert len(shapes) >= min_shapes, len(shapes)
    for e in shapes:
        width = float(e.get("stroke-width"))
        assert math.isfinite(width) and width > 0, e.attrib
        dash = e.get("stroke-dasharray")
        if dash is not None:
            assert all(math.isfinite(float(d)) and float(d) > 0 for d in dash.split()), dash
    return root


def stub_members(class_name):
    """The members ``python/graspless/_graspless.pyi`` declares for ``class_name`` (methods,
    properties and annotated attributes)."""
    import ast

    import graspless

    tree = ast.parse(Path(graspless.__file__).with_name("_graspless.pyi").read_text())
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and node.name == class_name:
            return {n.name for n in node.body if isinstance(n, ast.FunctionDef)} | {
                n.target.id for n in node.body if isinstance(n, ast.AnnAssign)
            }
    raise AssertionError(f"{class_name} has no stub")
