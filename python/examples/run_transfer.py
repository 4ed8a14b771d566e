"""The whole transfer with its Monte Carlo (`graspless run docs/data/tasks/rectangle_transfer.json`)."""

from pathlib import Path

import graspless

DATA = Path(__file__).resolve().parents[2] / "docs" / "data"

result = graspless.run_transfer(DATA / "tasks" / "rectangle_transfer.json")
print(result)
print("released at", result.release_pose, "with", result.release_velocity)
mc = result.monte_carlo
print(f"Monte Carlo over {mc['runs']} runs: position error median "
      f"{mc['position_error']['median']:.3e} m, p95 {mc['position_error']['p95']:.3e} m")
assert result.reached
