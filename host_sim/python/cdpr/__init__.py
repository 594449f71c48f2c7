"""cdpr: the cable-driven parallel robot project from Python.

  cdpr.cable     the firmware's closed-form hefty-cable model (papers/000 (15)-(36)), float32 or float64
  cdpr.catenary  the exact elastic catenary (forward: L0 -> forces, inverse: H -> L0)
  cdpr.robot     robot descriptions, inverse kinematics, forward statics on exact catenaries
  cdpr.tension   tension distribution (papers/000 Section III, papers/001 Section 3)
  cdpr.sim       one simulation run in this process, its cdpr_sim --json summary as a dict
  cdpr.sweep     many runs (or workspace points) on dask.distributed, one DataFrame row each (import it:
                 it needs pandas and distributed); python3 -m cdpr.sweep montecarlo|grid|workspace|benchmark

All functions take SI units. Bad input raises a cdpr.CdprError (a ValueError) whose message names the bad
value and whose `.status` is the C++ status name; the vectorised functions can return status arrays instead
(errors="status").
"""
from ._arrays import CdprError
from . import cable, catenary, robot, sim, tension

__all__ = ["CdprError", "cable", "catenary", "robot", "sim", "tension"]
