"""The package as a whole: the exception hierarchy, docstrings and stubs for every public
name, and the GIL released during long calls."""

import inspect
import json
import re
import threading
import time
from pathlib import Path

import pytest

import graspless
from conftest import stub_members

STUBS = Path(graspless.__file__).with_name("_graspless.pyi").read_text()


def test_error_hierarchy():
    for name in ["InputError", "FileError", "GeometryError", "PlanningError",
                 "StablePushError", "FenceError", "SlidingError", "TransferError",
                 "PushError", "ControlError", "OutOfRangeError", "InternalError"]:
        assert issubclass(getattr(graspless, name), graspless.Error), name
    for name in ["StablePushError", "FenceError", "SlidingError", "TransferError"]:
        assert issubclass(getattr(graspless, name), graspless.PlanningError)
    assert issubclass(graspless.InputError, ValueError)
    assert issubclass(graspless.FileError, OSError)


def test_every_public_name_has_docs_and_a_stub():
    for name in graspless.__all__:
        obj = getattr(graspless, name)
        if callable(obj):
            assert inspect.getdoc(obj), f"{name} has no docstring"
        if name.startswith("__") or name.endswith("Error") or name == "Error":
            continue
        assert re.search(rf"^(class |def )?{name}\b", STUBS, re.M), f"{name} not in stubs"


def test_every_class_member_has_docs_and_a_stub():
    for name in graspless.__all__:
        cls = getattr(graspless, name)
        if not inspect.isclass(cls) or issubclass(cls, BaseException):
            continue
        stubbed = stub_members(name)
        for attr in dir(cls):
            if attr.startswith("_") and attr != "_repr_svg_":
                continue
            assert attr in stubbed, f"{name}.{attr} not in stubs"
            assert inspect.getdoc(getattr(cls, attr)), f"{name}.{attr} has no docstring"


def test_answer_classes_document_every_field():
    # ControlRun and TransferResult answer their fields through __getattr__: help() shows
    # them only through the class docstring, which must name every stubbed field.
    for cls in [graspless.ControlRun, graspless.TransferResult]:
        doc = inspect.getdoc(cls)
        for name in stub_members(cls.__name__):
            if not name.startswith("_") and not hasattr(cls, name):
                assert f"`{name}`" in doc, f"{cls.__name__}.{name} not in its docstring"


def test_function_stubs_have_the_runtime_signatures():
    import ast

    tree = ast.parse(STUBS)
    stubs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    for name in graspless.__all__:
        obj = getattr(graspless, name)
        if inspect.isbuiltin(obj) or inspect.isfunction(obj):
            args = stubs[name].args
            declared = [a.arg for a in args.posonlyargs + args.args + args.kwonlyargs]
            assert declared == list(inspect.signature(obj).parameters), name


def test_help_reads_like_the_rust_docs():
    doc = inspect.getdoc(graspless.plan_slide)
    assert "release velocity" in doc and "thesis ch. 4" in doc
    sig = inspect.signature(graspless.plan_slide)
    assert list(sig.parameters)[:3] == ["part", "goal", "start"]
    assert sig.parameters["method"].default == "trust-region"
    for cls in [graspless.SlidePlan, graspless.Part, graspless.FencePlan]:
        for attr in ["to_dict"]:
            assert inspect.getdoc(getattr(cls, attr)), (cls, attr)


def test_long_calls_release_the_gil():
    # While a long call runs in a worker thread, this thread keeps running Python: it stamps
    # the clock every 1000 loops, and some stamps must fall in the middle half of the call.
    # With the GIL held through the call this thread could not run at all until it returned.
    done = threading.Event()
    span = {}

    def work():
        span["start"] = time.perf_counter()
        span["run"] = graspless.run_push_control("ch5-two-agent", rate=1000, samples=False)
        span["end"] = time.perf_counter()
        done.set()

    stamps = []
    worker = threading.Thread(target=work)
    worker.start()
    count = 0
    while not done.is_set():
        count += 1
        if count % 1000 == 0:
            stamps.append(time.perf_counter())
    worker.join()
    assert span["run"].ticks == 10000
    quarter = (span["end"] - span["start"]) / 4
    inside = [t for t in stamps if span["start"] + quarter < t < span["end"] - quarter]
    assert len(inside) > 10, (len(inside), len(stamps), span["end"] - span["start"])


def _refusals(data):
    rect = data / "parts" / "rectangle.json"
    tri = data / "parts" / "ch3_triangle.json"
    missing = data / "parts" / "no_such_part.json"
    return [
        # (Python call, expected class, the same request on the command line)
        (lambda: graspless.Part.from_file(missing), graspless.FileError, ["part", missing]),
        (lambda: graspless.simulate_slide(graspless.Part.from_file(rect), (0.1, 0, 0), mu=-1),
         graspless.Error, ["simulate-slide", "--part", rect, "--velocity", "0.1,0,0",
                           "--mu", "-1"]),
        (lambda: graspless.push(graspless.Part.from_file(tri), [[0, 0], [1, 0]],
                                finger_radius=-0.01),
         graspless.PushError, ["push", "--part", tri, "--pusher", "0,0:1,0",
                               "--finger-radius", "-0.01"]),
        (lambda: graspless.plan_fence_push(graspless.Part.from_file(tri), goal=(0.1, 0, 0),
                                           spacing=(0, 0)),
         graspless.Error, ["fence-push", "--part", tri, "--goal", "0.1,0,0",
                           "--spacing", "0,0"]),
        (lambda: graspless.run_transfer(data / "tasks" / "no_such_task.json"),
         graspless.FileError, ["run", data / "tasks" / "no_such_task.json"]),
    ]


def test_refusals_carry_the_cli_messages(data, cli):
    # Refusals by the crates (and of files) read as on the command line, except that a
    # message about one argument names the Python parameter (`spacing: ...`) where the
    # command line names its flag (`--spacing: ...`).
    for call, cls, args in _refusals(data):
        with pytest.raises(cls) as e:
            call()
        assert not isinstance(e.value, graspless.InternalError)
        code, _, stderr = cli(*args)
        assert code == 2, (args, code, stderr)
        theirs = re.sub(r"^graspless: --([a-z-]+):",
                        lambda m: "graspless: " + m.group(1).replace("-", "_") + ":",
                        stderr.strip())
        assert theirs == f"graspless: {e.value}", args


def test_work_beyond_a_ceiling_is_too_much_work(data, cli):
    # The command line's exit code 3 is graspless.TooMuchWorkError, whichever crate refused
    # (here cooperative control's closed-loop ticks), with the same one-line message.
    assert issubclass(graspless.TooMuchWorkError, graspless.InputError)
    with pytest.raises(graspless.TooMuchWorkError) as e:
        graspless.run_push_control("ch5-two-agent", rate=1e9)
    assert str(e.value).startswith("too much work: closed-loop ticks"), str(e.value)
    code, _, stderr = cli("push-control", "--scenario", "ch5-two-agent", "--rate", "1e9")
    assert code == 3, (code, stderr)
    assert stderr.strip() == f"graspless: {e.value}"


def test_the_sliding_crates_ceilings_are_too_much_work(data, cli, tmp_path):
    # A ceiling of the sliding crate inside a transfer task (once a generic setting error)
    # and inside a scenario file's plant: TooMuchWorkError, the command line's exit 3.
    task = json.loads((data / "tasks" / "rectangle_transfer.json").read_text())
    task["part"] = str(data / "parts" / "rectangle.json")
    task["runs"] = 0
    task["settings"] = {"planner": {"max_iterations": 10001}}
    with pytest.raises(graspless.TooMuchWorkError) as e:
        graspless.run_transfer(task)
    assert str(e.value) == "too much work: max_iterations: 10001 asked, the ceiling is 10000"
    f = tmp_path / "task.json"
    f.write_text(json.dumps(task))
    code, _, stderr = cli("run", f)
    assert code == 3 and stderr.strip() == f"graspless: {e.value}", (code, stderr)
    scenario = json.loads((data / "scenarios" / "ch5-two-agent.json").read_text())
    scenario["plant"] = {"max_steps": 1000001}
    s = tmp_path / "scenario.json"
    s.write_text(json.dumps(scenario))
    with pytest.raises(graspless.TooMuchWorkError, match="max_steps: 1.000001e6 asked"):
        graspless.run_push_control(s, rate=100)


def test_sample_counts_are_refused_beyond_their_ceilings_not_clamped():
    part = graspless.Part.disk(0.05, 1.0)
    assert part.outline(graspless.MAX_OUTLINE_SAMPLES).shape[0] >= graspless.MAX_OUTLINE_SAMPLES
    with pytest.raises(graspless.TooMuchWorkError, match="the ceiling is 100000"):
        part.outline(graspless.MAX_OUTLINE_SAMPLES + 1)
    with pytest.raises(graspless.InputError):
        part.outline(2)
    plan = graspless.plan_stable_push((1.0, 0.5, 0.3), samples=1)
    assert plan.trajectory.shape[0] == 2
    with pytest.raises(graspless.TooMuchWorkError, match="the ceiling is 1000000"):
        graspless.plan_stable_push((1.0, 0.5, 0.3),
                                   samples=graspless.MAX_TRAJECTORY_SAMPLES + 1)
    with pytest.raises(graspless.InputError):
        graspless.plan_stable_push((1.0, 0.5, 0.3), samples=0)
