"""Release-velocity planning (`graspless slide --part rectangle.json --goal 0.3,0.1,1.0`)."""

from pathlib import Path

import graspless

DATA = Path(__file__).resolve().parents[2] / "docs" / "data"

part = graspless.Part.from_file(DATA / "parts" / "rectangle.json")
plan = graspless.plan_slide(part, goal=(0.3, 0.1, 1.0))
v = plan.release_velocity
print(f"{plan.status}: release at vx={v.vx:.4f} m/s, vy={v.vy:.4f} m/s, omega={v.omega:.4f} rad/s")
traj = plan.trajectory  # (n, 8): graspless.SLIDE_COLUMNS
print("slides for", plan.travel_time, "s;", traj.shape[0], "samples; rests at", plan.final_pose)
assert plan.converged
