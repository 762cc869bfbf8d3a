"""Contact events extracted from a MuJoCo simulation: impacts carry the approach speed, slides scrape."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim_rig.audio import ContactAudio
from sim_rig.audio.mujoco_contacts import ContactEventSource

XML = """
<mujoco>
  <option timestep="0.001"/>
  <worldbody>
    <geom name="table" type="plane" size="1 1 0.1"/>
    <body name="ball" pos="0 0 0.1"><freejoint/><geom name="ball" type="sphere" size="0.02" mass="0.05"/></body>
    <body name="block" pos="0.3 0 0.0205"><freejoint/>
      <geom name="block" type="box" size="0.02 0.02 0.02" mass="0.1"
      friction="0.3"/></body>
  </worldbody>
</mujoco>
"""


def simulate(steps: int = 200, control_every: int = 10, slide_speed: float = 0.3, forget: bool = False):
    """The ball's drop and the block's slide as events; `forget`: drop the memory of the last step's contact
    list before each step, so every step takes the full path."""
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    data.qvel[6] = slide_speed  # push the block along x
    source = ContactEventSource(model, {"table": "pla", "ball": "steel", "block": "wood"}, listen=["table"])
    events = []
    for k in range(steps):
        mujoco.mj_step(model, data)
        if forget:
            source._last_geoms = None
        source.observe(data)
        if k % control_every == control_every - 1:
            events += source.pop_events(control_every * model.opt.timestep)
    return events


def test_a_dropped_ball_makes_one_impact_at_its_fall_speed() -> None:
    impacts = [e for e in simulate() if e.kind == "impact" and e.partner == "steel"]
    assert len(impacts) == 1
    hit = impacts[0]
    assert hit.normal_speed_mps == pytest.approx(np.sqrt(2 * 9.81 * 0.08), rel=0.03)
    assert hit.material == "pla" and hit.mass_kg == pytest.approx(0.05)
    assert hit.radius_m == pytest.approx(0.02)
    assert hit.time_s == pytest.approx(np.sqrt(2 * 0.08 / 9.81), abs=0.003)


def test_a_sliding_block_scrapes_once_per_control_step() -> None:
    scrapes = [e for e in simulate() if e.kind == "scrape"]
    assert scrapes and all(e.material == "pla" and e.partner == "wood" for e in scrapes)
    assert len({e.track for e in scrapes}) == 1
    assert scrapes[0].slip_speed_mps > 0.05
    assert np.median([e.normal_force_n for e in scrapes]) == pytest.approx(0.1 * 9.81, rel=0.2)
    starts = [e.time_s for e in scrapes]
    assert np.allclose(np.diff(starts), 0.01)  # contiguous segments: one continuous slide


def test_a_step_with_the_last_step_s_contact_list_gives_what_the_full_path_gives() -> None:
    remembered, full = simulate(400), simulate(400, forget=True)
    assert len(remembered) >= 5 and {e.kind for e in remembered} == {"impact", "scrape"}
    assert remembered == full


def test_extracted_events_render() -> None:
    y = ContactAudio(seed=0).render(simulate(), 0.3)
    assert np.isfinite(y).all() and np.abs(y).max() > 0.01
