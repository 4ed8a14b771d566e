"""The package as a whole: the exception hierarchy, docstrings and stubs for every public
name, and the GIL released during long calls."""

import inspect
import re
import threading
import time
from pathlib import Path

import pytest

import graspless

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
