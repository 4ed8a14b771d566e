"""Mass properties of a part and its two-finger equilibria (`graspless part ... --spacing`)."""

import json
from pathlib import Path

import graspless

DATA = Path(__file__).resolve().parents[2] / "docs" / "data"

part = graspless.Part.from_file(DATA / "parts" / "ch3_triangle.json")
print(f"{part}: mass {part.mass:.4g} kg, com {part.com}, inertia {part.inertia:.4g} kg m^2")
answer = part.properties(spacing=(0.06, 0.0))
for eq in answer["equilibria"]:
    print("equilibrium: part pose in the agent frame", eq["contact"]["pose"])
print(json.dumps(answer)[:200], "...")
