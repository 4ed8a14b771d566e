"""Support friction on a moving part (`graspless support-load ... --twist 0.1,0,2 --mu 0.3`)."""

from pathlib import Path

import graspless

DATA = Path(__file__).resolve().parents[2] / "docs" / "data"

part = graspless.Part.from_file(DATA / "parts" / "ch3_triangle.json")
load = part.support_load((0.1, 0.0, 2.0), mu=0.3)
fx, fy, torque = load.wrench
print(f"force ({fx:.4g}, {fy:.4g}) N, torque {torque:.4g} N m, power {load.power:.4g} W")
