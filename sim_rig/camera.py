"""Offscreen RGB-D rendering of one MuJoCo camera: colour and metric depth from a single render pass.

mujoco.Renderer renders twice for colour plus depth; reading both buffers after one `mjr_render`
halves the cost. Uses the public GL/mjr API (EGL under MUJOCO_GL=egl).

A GL context's first `MjrContext` costs ~0.2-0.3 s on software GL; later ones, for any model, ~15 ms. So
whoever builds one world after another (the rig, on every scene load) passes one `GLContexts` to all of
their cameras instead of letting each camera open its own context.
"""

from __future__ import annotations

import mujoco
import numpy as np


class GLContexts:
    """Offscreen GL contexts by size, shared by the cameras of successive worlds and freed together."""

    def __init__(self) -> None:
        self._contexts: dict[tuple[int, int], mujoco.GLContext] = {}

    def get(self, width: int, height: int) -> mujoco.GLContext:
        if (width, height) not in self._contexts:
            self._contexts[width, height] = mujoco.GLContext(width, height)
        return self._contexts[width, height]

    def close(self) -> None:
        for context in self._contexts.values():
            context.free()
        self._contexts.clear()


class RgbdCamera:
    def __init__(self, model: mujoco.MjModel, camera: str, width: int, height: int,
                 contexts: GLContexts | None = None) -> None:
        """Renders in a context from `contexts` (kept open on `close`), or else in one of its own."""
        self.model, self.width, self.height = model, width, height
        self.camera_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if self.camera_id < 0:
            raise KeyError(f"no camera {camera!r} in the model")
        self._owns_gl = contexts is None
        self._gl = mujoco.GLContext(width, height) if contexts is None else contexts.get(width, height)
        self._gl.make_current()
        self._context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        self._context.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR  # the mapping the formula below inverts
        self._scene = mujoco.MjvScene(model, maxgeom=10000)
        self._option = mujoco.MjvOption()
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._camera.fixedcamid = self.camera_id
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._rgb = np.empty((height, width, 3), np.uint8)
        self._zbuf = np.empty((height, width), np.float32)
        extent = model.stat.extent
        near, far = np.float32(model.vis.map.znear * extent), np.float32(model.vis.map.zfar * extent)
        # Reverse-Z perspective (as MuJoCo sets it up): metric depth = d / (z + c).
        c = -(far + near) / (far - near)
        d = -(np.float32(2) * far * near) / (far - near)
        self._c, self._d = np.float32(-0.5) * c - np.float32(0.5), np.float32(-0.5) * d

    def render(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """(H×W×3 uint8 RGB, H×W float32 depth in metres along the optical axis)."""
        self._gl.make_current()
        mujoco.mjv_updateScene(self.model, data, self._option, None, self._camera,
                               mujoco.mjtCatBit.mjCAT_ALL, self._scene)
        mujoco.mjr_render(self._rect, self._scene, self._context)
        mujoco.mjr_readPixels(self._rgb, self._zbuf, self._rect, self._context)
        depth = (self._d / (self._zbuf.astype(np.float64) + self._c)).astype(np.float32)
        return np.flipud(self._rgb).copy(), np.flipud(depth).copy()  # GL rows run bottom-up

    def close(self) -> None:
        self._gl.make_current()
        self._context.free()
        if self._owns_gl:
            self._gl.free()
