"""The speed-up of a thread pool of Python callers (docs/python.md, "Threads").

Every planner releases the GIL while it works, so plans submitted from several Python
threads run in parallel. Plans a batch of release velocities (the ch. 4 planner, random goals
around the Table 4.1 rectangle goal) serially and with a thread pool of 1, 2 and 4 workers,
and prints wall times and speed-ups. A timed script, not a test.
"""

import argparse
import json
import os
import random
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path

import graspless

DATA = Path(__file__).resolve().parents[2] / "docs" / "data"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tasks", type=int, default=200)
    args = ap.parse_args()
    table = json.loads((DATA / "thesis" / "ch4.json").read_text())["table_4_1"]
    x, y, th = next(r for r in table if r["part"] == "rectangle")["goal"]
    part = graspless.Part.from_file(DATA / "parts" / "rectangle.json")
    rng = random.Random(1)
    goals = [(x * rng.uniform(0.5, 1.5), y * rng.uniform(0.5, 1.5), th * rng.uniform(0.5, 1.5))
             for _ in range(args.tasks)]

    plan = _Plan(part)

    t0 = time.perf_counter()
    serial = [plan(g) for g in goals]
    base = time.perf_counter() - t0
    print(f"{args.tasks} plans on {os.cpu_count()} cores; serial: {base:.3f} s")
    for workers in [1, 2, 4]:
        with ThreadPoolExecutor(workers) as pool:
            t0 = time.perf_counter()
            out = list(pool.map(plan, goals))
            wall = time.perf_counter() - t0
        assert out == serial
        print(f"thread pool of {workers}: {wall:.3f} s, speed-up {base / wall:.2f}x")
    # What the machine gives at this moment: the same batch in two processes (no GIL at
    # all). On a machine shared with other work this bounds the threads' speed-up.
    with ProcessPoolExecutor(2, initializer=_init, initargs=(str(DATA),)) as pool:
        list(pool.map(_plan_in_process, goals[:2]))
        t0 = time.perf_counter()
        out = list(pool.map(_plan_in_process, goals, chunksize=max(1, len(goals) // 8)))
        wall = time.perf_counter() - t0
    assert out == serial
    print(f"process pool of 2 (baseline): {wall:.3f} s, speed-up {base / wall:.2f}x")


class _Plan:
    def __init__(self, part):
        self.part = part

    def __call__(self, goal):
        return graspless.plan_slide(self.part, goal=goal).converged


_PART = None


def _init(data):
    global _PART
    _PART = graspless.Part.from_file(Path(data) / "parts" / "rectangle.json")


def _plan_in_process(goal):
    return graspless.plan_slide(_PART, goal=goal).converged


if __name__ == "__main__":
    main()
