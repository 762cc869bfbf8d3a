"""Camera extrinsics on disk: one JSON file per camera, written atomically, read back at start."""

from __future__ import annotations

import json
import logging
import os
import tempfile
from pathlib import Path

import numpy as np

from schemas.base import Transform
from services.core import BadRequest

log = logging.getLogger(__name__)


def check_rigid(transform: Transform) -> None:
    """Refuse matrices that are not a rigid transform (a calibration bug should not reach the pipeline)."""
    m = np.asarray(transform.matrix, dtype=float)
    if m.shape != (4, 4):
        raise BadRequest(f"extrinsics must be 4×4, got {list(m.shape)}")
    if not np.all(np.isfinite(m)):
        raise BadRequest("extrinsics contain non-finite values")
    if not np.allclose(m[3], [0, 0, 0, 1], atol=1e-9):
        raise BadRequest(f"extrinsics last row must be [0, 0, 0, 1], got {m[3].tolist()}")
    r = m[:3, :3]
    if not np.allclose(r.T @ r, np.eye(3), atol=1e-4) or np.linalg.det(r) < 0:
        raise BadRequest("extrinsics rotation is not orthonormal with determinant +1")


class ExtrinsicsStore:
    def __init__(self, directory: Path) -> None:
        self.directory = Path(directory)

    def path(self, camera: str) -> Path:
        return self.directory / f"camera_{camera}_extrinsics.json"

    def load(self, camera: str) -> Transform | None:
        """The stored transform, None if none was stored; an unreadable file is reported and ignored."""
        path = self.path(camera)
        if not path.exists():
            return None
        try:
            return Transform.model_validate_json(path.read_text())
        except (OSError, ValueError) as exc:
            log.error("ignoring unreadable extrinsics", extra={"path": str(path), "error": str(exc)})
            return None

    def save(self, camera: str, transform: Transform) -> None:
        """Write to a temporary file in the same folder, fsync, rename: a crash leaves the old file or the
        new one, never half of one."""
        self.directory.mkdir(parents=True, exist_ok=True)
        path = self.path(camera)
        fd, tmp = tempfile.mkstemp(prefix=path.name, suffix=".tmp", dir=self.directory)
        try:
            with os.fdopen(fd, "w") as f:
                f.write(json.dumps(transform.model_dump(mode="json"), indent=2))
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
