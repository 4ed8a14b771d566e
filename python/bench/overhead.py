"""The cost of calling the ch. 4 release planner from Python (docs/python.md, "Speed").

Times ``graspless.plan_slide`` for the Table 4.1 rectangle task against the same Rust work
(planner construction and plan, default settings) timed inside the same extension by
``graspless._graspless._rust_plan_slide_times``: same build, same machine. The two are timed
in pairs, one right after the other, so that load from other processes hits both alike, and
the overhead is the median of the pairs' ratios, in wall time and in the calling thread's
CPU time (which other processes cannot inflate). A timed script, not a test:
``python python/bench/overhead.py``.
"""

import argparse
import json
import statistics
import time
from pathlib import Path

import graspless
from graspless import _graspless

DATA = Path(__file__).resolve().parents[2] / "docs" / "data"


def pairs(part, goal, n):
    """(rust wall, python wall, rust thread-CPU, python thread-CPU) per pair."""
    out = []
    for _ in range(n):
        c0 = time.thread_time()
        rust_wall = _graspless._rust_plan_slide_times(part, goal, None, 1)[0]
        c1 = time.thread_time()
        t0 = time.perf_counter()
        graspless.plan_slide(part, goal=goal)
        py_wall = time.perf_counter() - t0
        c2 = time.thread_time()
        out.append((rust_wall, py_wall, c1 - c0, c2 - c1))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pairs", type=int, default=400)
    args = ap.parse_args()
    table = json.loads((DATA / "thesis" / "ch4.json").read_text())["table_4_1"]
    goal = next(r for r in table if r["part"] == "rectangle")["goal"]
    part = graspless.Part.from_file(DATA / "parts" / "rectangle.json")
    assert graspless.plan_slide(part, goal=goal).converged
    med = statistics.median
    p = pairs(part, goal, args.pairs)
    wall = med(b / a - 1 for a, b, _, _ in p)
    cpu = med(d / c - 1 for _, _, c, d in p)
    print(f"task: rectangle to the Table 4.1 goal {goal}, {len(p)} pairs")
    print(f"Rust call (planner + plan): median {med(a for a, *_ in p) * 1e3:.3f} ms wall")
    print(f"Python plan_slide(...):     median {med(b for _, b, *_ in p) * 1e3:.3f} ms wall")
    print(f"overhead, median of pairs: {100 * wall:.2f} % wall, {100 * cpu:.2f} % thread CPU")
    # The fixed cost of a call: a goal at the start needs no iteration.
    f = pairs(part, (0, 0, 0), args.pairs)
    fixed = med(b - a for a, b, _, _ in f)
    print(f"fixed cost of a call (goal at the start, no iteration): {fixed * 1e6:.1f} us "
          f"= {100 * fixed / med(a for a, *_ in p):.2f} % of the plan")


if __name__ == "__main__":
    main()
