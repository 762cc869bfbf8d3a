"""The rig as a service: owns the `World`, steps it on the simulated clock, answers scene requests."""

from __future__ import annotations

import time
from pathlib import Path

import mujoco
import yaml

from schemas.base import Pose, Quaternion, Stamp, Vector3
from schemas.rig import GenerateScene, SceneInfo, SceneList, SceneListQuery, SceneLoad, SceneReset, Truth, TruthObject
from schemas.sensors import CameraIntrinsics, RgbdFrame
from services.core import BadRequest, NotFound
from sim_rig.camera import GLContexts
from sim_rig.scene import Scene, generate
from sim_rig.settings import SCENES_DIR, RigSettings
from sim_rig.world import CAMERA_NAME, World


def shipped_scenes() -> dict[str, Path]:
    return {p.stem: p for p in sorted(SCENES_DIR.glob("*.yaml"))}


def scene_from_setting(value: str) -> Scene:
    scenes = shipped_scenes()
    if value in scenes:
        return Scene.load(scenes[value])
    path = Path(value)
    if path.exists():
        return Scene.load(path)
    raise NotFound(f"no shipped scene or file {value!r}; shipped: {sorted(scenes)}")


class Rig:
    def __init__(self, settings: RigSettings) -> None:
        self.settings = settings
        self.gl = GLContexts()  # one context for every scene's camera: a new one costs ~0.3 s on each load
        self.world = World(scene_from_setting(settings.scene), self.gl)
        self._wall_start = time.monotonic()
        self._sim_start = 0.0
        self.seq = 0

    # --- scene requests ------------------------------------------------------------------------
    def _replace(self, scene: Scene) -> SceneInfo:
        try:
            world = World(scene, self.gl)
        except (ValueError, KeyError) as exc:
            raise BadRequest(f"cannot build scene: {exc}") from exc
        self.world.close()
        self.world = world
        self.restart_clock()
        return self.info()

    async def load(self, request: SceneLoad) -> SceneInfo:
        if request.name is not None:
            scenes = shipped_scenes()
            if request.name not in scenes:
                raise NotFound(f"no shipped scene {request.name!r}; shipped: {sorted(scenes)}")
            return self._replace(Scene.load(scenes[request.name]))
        if request.text is not None:
            try:
                scene = Scene.model_validate(yaml.safe_load(request.text))
            except (yaml.YAMLError, ValueError) as exc:
                raise BadRequest(f"not a valid scene: {exc}") from exc
            return self._replace(scene)
        gen: GenerateScene = request.generate  # type: ignore[assignment]  # the model guarantees one is set
        try:
            scene = generate(gen.seed, gen.n_objects, gen.kinds or None, reference_fraction=gen.reference_fraction)
        except ValueError as exc:
            raise BadRequest(str(exc)) from exc
        return self._replace(scene)

    async def reset(self, _: SceneReset) -> SceneInfo:
        return self._replace(self.world.scene)

    async def list(self, _: SceneListQuery) -> SceneList:
        return SceneList(scenes=sorted(shipped_scenes()))

    def info(self) -> SceneInfo:
        scene = self.world.scene
        return SceneInfo(name=scene.name, seed=scene.seed, objects=[o.name for o in scene.objects],
                         sim_time_s=self.world.time, mujoco_version=mujoco.__version__,
                         scene_yaml=yaml.safe_dump(scene.model_dump(mode="json"), sort_keys=False))

    # --- clock ---------------------------------------------------------------------------------
    def restart_clock(self) -> None:
        self._wall_start, self._sim_start = time.monotonic(), self.world.time

    def real_time_factor(self) -> float:
        wall = time.monotonic() - self._wall_start
        return (self.world.time - self._sim_start) / wall if wall > 0 else 0.0

    def wall_lead_s(self) -> float:
        """How far the simulated clock runs ahead of the wall clock (realtime mode sleeps this long)."""
        return (self.world.time - self._sim_start) - (time.monotonic() - self._wall_start)

    def stamp(self, frame_id: str = "", t: float | None = None) -> Stamp:
        """Now (or `t`), numbered in the order the rig publishes."""
        self.seq += 1
        return Stamp(t=self.world.time if t is None else t, seq=self.seq, frame_id=frame_id)

    # --- device streams and truth --------------------------------------------------------------
    def camera_frame(self) -> RgbdFrame:
        rgb, depth = self.world.render_rgbd()
        fx, fy, cx, cy = self.world.intrinsics()
        height, width = depth.shape
        return RgbdFrame(stamp=self.stamp(CAMERA_NAME), camera=self.settings.camera, rgb=rgb, depth=depth,
                         intrinsics=CameraIntrinsics(width=width, height=height, fx=fx, fy=fy, cx=cx, cy=cy))

    def truth(self) -> Truth:
        objects = [TruthObject(name=t.name, kind=t.kind, ripeness=t.ripeness, shore00=t.shore00,
                               pose=Pose(position=Vector3(x=t.position[0], y=t.position[1], z=t.position[2]),
                                         orientation=Quaternion(w=t.quat[0], x=t.quat[1], y=t.quat[2], z=t.quat[3])))
                   for t in self.world.truth()]
        return Truth(stamp=self.stamp("base"), scene=self.world.scene.name, objects=objects)


def due(now: float, last: float | None, hz: float) -> bool:
    """True when a stream at `hz` should publish at simulated time `now` (1 µs slack for float steps)."""
    return last is None or now - last >= 1.0 / hz - 1e-6
