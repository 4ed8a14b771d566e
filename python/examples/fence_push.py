"""A two-finger virtual-fence plan replayed in the quasi-static referee
(`graspless fence-push --part ch3_triangle.json --goal -0.2,0.25,2.9845 --spacing 0.06,0`)."""

from pathlib import Path

import graspless

DATA = Path(__file__).resolve().parents[2] / "docs" / "data"

part = graspless.Part.from_file(DATA / "parts" / "ch3_triangle.json")
plan = graspless.plan_fence_push(part, goal=(-0.2, 0.25, 2.9845130209103035), spacing=(0.06, 0))
print(plan)
for p in plan.pushes[:3]:
    print(f"  {p['kind']:>15} {p['direction']:>4} push of {p['distance']:.4f} m")
print("referee ends", plan.goal_error.position, "m from the goal")
assert plan.reached
