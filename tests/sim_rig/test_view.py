"""`tactex rig view` writes the four pictures, and a press follows TactEx's collection."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from services.tactile.metrics import ssim_volume
from sim_rig.press import press
from sim_rig.rig import scene_from_setting
from sim_rig.scene import Scene, SceneObject
from sim_rig.view import write_views
from sim_rig.world import World


def test_press_collects_a_reference_and_eight_frames_past_contact() -> None:
    world = World(Scene(objects=[SceneObject(kind="sphere", shore00=50, length_mm=35, x=-0.1, y=-0.45)]))
    world.settle(0.3)
    result = press(world, "sphere_0")
    assert len(result.frames) == 8 and np.allclose(np.diff(result.depths_mm), 0.25)
    ssims = [ssim_volume(result.reference, f) for f in result.frames]
    assert ssims[0] <= 0.96 and ssims[-1] < ssims[0]  # contact from the first frame, deeper after


def test_rig_view_writes_pictures(tmp_path: Path) -> None:
    written = write_views(scene_from_setting("reference_cubes"), tmp_path, target="sphere_0")
    assert [p.name for p in written] == ["camera.png", "depth.png", "tactile_press_sphere_0.png",
                                         "audio_tap_sphere_0.png"]
    camera = cv2.imread(str(written[0]))
    strip = cv2.imread(str(written[2]))
    assert camera.shape == (480, 640, 3) and strip.shape == (256, 9 * 256, 3)
