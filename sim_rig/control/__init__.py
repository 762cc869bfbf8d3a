"""Arm controllers of the rig: Cartesian moves on mink IK, writing position-actuator commands."""

from sim_rig.control.cartesian import CartesianController, TrapezoidProfile, tool_down
from sim_rig.control.errors import MotionError, UnreachableError, WorkspaceError

__all__ = ["CartesianController", "MotionError", "TrapezoidProfile", "UnreachableError", "WorkspaceError",
           "tool_down"]
