"""A part pushed by one finger along a line (`graspless push --part ch3_triangle.json
--pusher 0.01,-0.05:0.01,0.05`)."""

from pathlib import Path

import graspless

DATA = Path(__file__).resolve().parents[2] / "docs" / "data"

part = graspless.Part.from_file(DATA / "parts" / "ch3_triangle.json")
run = graspless.push(part, [[0.01, -0.05], [0.01, 0.05]])
modes = [graspless.PUSH_MODES[int(m)] for m in run.trajectory[:, 4]]
print(run)
print("first contact after", run.first_contact, "m; modes used:", sorted(set(modes)))
