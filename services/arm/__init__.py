"""Arm service: one arm's driver (backends sim, xarm), motion primitives, the tactile probe, safety.

`python -m services.arm` serves ARM_COMMAND for arm `TACTEX_ARM_ARM` (default "main") one command at a
time, publishes ARM_STATE and obeys ARM_ESTOP. Settings: `services/arm/settings.py` (prefix `TACTEX_ARM_`).

Modules: `backends/` (registry; `sim` drives the rig, `xarm` the xArm SDK), `motion.py` (move_to, home,
delta_step, each workspace-checked, speed-capped and force-guarded), `probe.py` (the TactEx probe),
`executor.py` (queue, Stop, e-stop latch), `tactile_client.py` (canonical tactile topics only).

Probe speeds (defaults): 0.25 m/s to the hover point (+80 mm) and back, 0.1 m/s guarded descent to
20 mm above the target, 1 mm search steps at 0.02 m/s, 0.25 mm press steps at 0.01 m/s, 1 m/s²
acceleration (the xArm SDK defaults are 0.1 m/s, 2 m/s²; the 850's maximum speed is 1 m/s). On the
rig a 30 mm reference cube takes about 6 s of simulated time from hover to retract.
"""
