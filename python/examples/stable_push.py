"""The time-optimal stable push of thesis §2.4 (`graspless stable-push --goal 5,0,4.712389`)."""

import math

import graspless

plan = graspless.plan_stable_push(goal=(5, 0, 1.5 * math.pi))
print(plan)
for seg in plan.segments:
    print(f"  {seg['motion']} for {seg['duration']:.4f} s")
t = plan.trajectory  # (n, 4): time, x, y, theta
print("samples:", t.shape, "ends at", t[-1, 1:])
assert plan.sequence == "PRP" and abs(plan.total_time - 11.712) < 1e-3
