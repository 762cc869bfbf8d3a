"""Exact per-object masks of the table camera from MuJoCo's segmentation buffer. Privileged truth.

`mujoco.Renderer` with segmentation rendering gives (object id, object type) per pixel; geom ids are
mapped to the scene object whose body owns them. The masks line up pixel for pixel with
`World.render_rgbd()` (same camera, same resolution). Used for training data, evaluation, tests and
the `oracle` segmentation backend — never by the pipeline itself.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np

from schemas.rig import TruthMasks as TruthMasksReply
from schemas.rig import TruthMasksQuery
from services.core import NotFound
from sim_rig.world import CAMERA_NAME, World

if TYPE_CHECKING:
    from sim_rig.rig import Rig


class TruthMasks:
    """Renders the instance map of one world: 0 = background, k + 1 = `world.scene.objects[k]`."""

    def __init__(self, world: World) -> None:
        self.world = world
        width, height = world.scene.camera.size
        self._renderer = mujoco.Renderer(world.model, height, width)
        self._renderer.enable_segmentation_rendering()
        # geom id → 1-based index of the scene object owning it (0: table, arm, floor, ...)
        owner = {mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_BODY, o.name): k + 1
                 for k, o in enumerate(world.scene.objects)}
        self._geom_object = np.array([owner.get(int(b), 0) for b in world.model.geom_bodyid], np.int16)

    @property
    def names(self) -> list[str]:
        return [o.name for o in self.world.scene.objects]

    @property
    def kinds(self) -> list[str]:
        return [o.kind for o in self.world.scene.objects]

    def instance_map(self) -> np.ndarray:
        """H×W int16: which scene object each pixel shows (0 = none), for the world's current state."""
        self._renderer.update_scene(self.world.data, camera=CAMERA_NAME)
        seg = self._renderer.render()
        ids, types = seg[..., 0], seg[..., 1]
        is_geom = (types == int(mujoco.mjtObj.mjOBJ_GEOM)) & (ids >= 0)
        out = np.zeros(ids.shape, np.int16)
        out[is_geom] = self._geom_object[ids[is_geom]]
        return out

    def close(self) -> None:
        self._renderer.close()


class TruthMasksResponder:
    """Answers RIG_TRUTH_MASKS for the rig's current world (a renderer per world, made on first use)."""

    def __init__(self, rig: Rig) -> None:
        self.rig = rig
        self._masks: TruthMasks | None = None

    async def answer(self, request: TruthMasksQuery) -> TruthMasksReply:
        if request.camera != self.rig.settings.camera:
            raise NotFound(f"the rig renders camera {self.rig.settings.camera!r}, not {request.camera!r}")
        world = self.rig.world
        if self._masks is None or self._masks.world is not world:  # a scene was loaded since
            self.close()
            self._masks = TruthMasks(world)
        return TruthMasksReply(stamp=self.rig.stamp(CAMERA_NAME), scene=world.scene.name, camera=request.camera,
                               instances=self._masks.instance_map(), objects=self._masks.names,
                               kinds=self._masks.kinds)

    def close(self) -> None:
        if self._masks is not None:
            self._masks.close()
            self._masks = None
