"""Arm service settings. Env prefix `TACTEX_ARM_` (tuples and lists as JSON, e.g. `[0.1, 0.2, 0.3]`)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

# The rig's uFactory 850 home (GelSight pad 0.35 m in front of the base, 0.30 m up, pointing down).
UF850_HOME_RAD = (0.0, -0.0585, -0.5302, 0.0, -0.4717, 0.0)


class ArmSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_ARM_", extra="ignore")

    arm: str = "main"
    backend: Literal["sim", "xarm"] = "sim"
    xarm_ip: str | None = Field(None, description="the xArm controller's address (required by the xarm backend)")

    # The TactEx object area (x −0.30..0.10, y −0.65..−0.30 m) plus 0.10 m margin, widened to take in
    # the home pose (0.35, 0, 0.30) so every transit between them stays inside the box.
    workspace_lo: tuple[float, float, float] = (-0.40, -0.75, 0.0)
    workspace_hi: tuple[float, float, float] = (0.45, 0.10, 0.45)
    home_joints_rad: tuple[float, ...] = UF850_HOME_RAD

    # Speeds: the xArm SDK's default TCP speed is 100 mm/s, the 850's maximum 1000 mm/s.
    speed_mps: float = Field(0.1, gt=0, description="default speed of move_to and delta_step")
    max_speed_mps: float = Field(1.0, gt=0, description="every requested speed is clipped to this")
    # The TactEx paper names the arm's speed among its latencies' causes. Transit runs in free air at hover
    # height; at 0.5 m/s (half the 850's cap; at the rig's 1 m/s² only moves over 0.25 m reach it) the
    # readings of Sc4 seed 0, pressed three times through the stack, stayed within their spread at 0.25 m/s.
    transit_speed_mps: float = Field(0.5, gt=0, description="probe: to the hover point, down to the search, retract")
    # The search and press steps keep the driver's working acceleration (the sim's 1 m/s², at which the
    # hardness datasets were made: at 2 m/s² for every move, Sc4 seed 0's mango read 68.8-72.8 against
    # 72.6-79.1). Moves at hover height are in free air, so they take the xArm SDK's default 2 m/s²: 0.31 s
    # less robot time per object (in process, the moves to hover and the retracts over Sc4 seed 0's five
    # objects). The fast part of the descent keeps the working acceleration: it may meet an object taller
    # than aimed at (at 2 m/s² too it would save another 0.13 s).
    transit_accel_mps2: float = Field(2.0, gt=0, description="probe: acceleration of the moves at hover height "
                                      "(to the hover point, retract)")
    descent_speed_mps: float = Field(0.05, gt=0, description="probe: hover down to the search start (guarded: an "
                                                           "object taller than expected stops it)")
    descent_slow_m: float = Field(0.008, ge=0, description="probe: only the last this-much of the descent to the "
                                  "search start is at descent speed; above it the tool moves at transit speed (the "
                                  "orchestrator's detected tops are within 3 mm)")
    search_speed_mps: float = Field(0.02, gt=0, description="probe: 1 mm search steps")
    press_speed_mps: float = Field(0.01, gt=0, description="probe: 0.25 mm press steps")
    max_delta_m: float = Field(0.02, gt=0, description="largest translation of one delta step")
    max_delta_rad: float = Field(0.2, gt=0, description="largest rotation of one delta step")
    pour_axis: tuple[float, float, float] = Field((1.0, 0.0, 0.0), description="tool-frame axis a delta step's "
                                                  "drot_rad turns about: how the held cup is mounted (the MULSA "
                                                  "task rig's side grasp pours about tool -z)")
    delta_track_m: float = Field(0.005, gt=0, description="a delta step continues from the previous step's "
                                 "target while the TCP is this close to it, else from the measured TCP")
    delta_track_rad: float = Field(0.05, gt=0, description="… and while its orientation is this close (a robot "
                                   "reset or moved by hand between steps starts a new stream)")

    # Probe geometry: the target is the object's 3-D centroid, the median of its *visible* surface, which lies
    # below the top. The stepped search starts 30 mm above it; on a taller object the guarded descent before it
    # halts at `contact_force_n` — slowly enough (0.05 m/s) that a hard object's force spike stays under the
    # safety watchdog's 30 N (at 0.1 m/s an unripe banana read 39 N and e-stopped the arm).
    hover_height_m: float = Field(0.08, gt=0, description="least safety height above the target "
                                                        "(TactEx: +80 mm)")
    search_above_m: float = Field(0.03, ge=0, description="stepped search starts this far above the target")
    search_below_m: float = Field(0.02, ge=0, description="and gives up this far below it")
    search_step_mm: float = Field(1.0, gt=0)
    search_backoff_m: float = Field(0.005, ge=0, description="contact on the first search step: search again "
                                    "from this much higher (the target was misjudged low)")
    contact_force_n: float = Field(2.0, gt=0, description="search: a wrist force above this is contact too (a flat "
                                                          "face fills the gel evenly and moves few markers)")
    max_press_mm: float = Field(6.0, gt=0, description="the gel's limit: never press deeper past contact")

    max_force_n: float = Field(30.0, gt=0, description="any move aborts above this wrist force")
    control_tick_s: float = Field(0.02, gt=0, description="xarm: state polling period; the e-stop "
                                  "itself acts on arrival, well inside one tick")
    queue_size: int = Field(4, ge=0, description="commands waiting behind the running one")
    tactile_sensor: str = "gelsight"
    wrench_sensor: str = "wrist"
    connect_wait_s: float = Field(10.0, gt=0, description="how long a command waits for the backend to connect")
    tactile_timeout_s: float = Field(3.0, gt=0, description="wall seconds to wait for a tactile frame or state")
