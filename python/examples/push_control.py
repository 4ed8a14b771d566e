"""Cooperative pushing in closed loop (`graspless push-control --scenario ch6-three-agent
--gamma 0.1`)."""

import graspless

run = graspless.run_push_control("ch6-three-agent", gamma=0.1)
print(run)
print(f"max position error {run.max_position_error:.3e} m, peak normal force "
      f"{run.max_normal_force:.3f} N over {run.ticks} ticks")
samples = run.samples  # (n, 13): graspless.CONTROL_COLUMNS
print("recorded", samples.shape[0], "ticks;", run.forces.shape[1] // 2, "agents")
assert run.tracked
