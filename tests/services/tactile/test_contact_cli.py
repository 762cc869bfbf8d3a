"""`tactex tactile contact-metrics` reproduces what the TactEx rig recorded on all 24 contact frames."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.services.tactile.test_metrics import DATA, _recorded_rows, needs_data

TACTEX = Path(sys.executable).with_name("tactex")


@needs_data
@pytest.mark.parametrize("key", sorted({f"{r['Object']}_{r['Hardness_Level']}" for r in _recorded_rows()}))
def test_cli_reproduces_the_recorded_metrics(key: str) -> None:
    rows = sorted((r for r in _recorded_rows() if f"{r['Object']}_{r['Hardness_Level']}" == key),
                  key=lambda r: int(r["Contact"]))
    frames = [str(DATA / f"{key}_Contact{r['Contact']}_0.png") for r in rows]
    out = subprocess.run([str(TACTEX), "tactile", "contact-metrics", str(DATA / f"{key}_Ref_0.png"), *frames],
                         capture_output=True, text=True, check=True).stdout.splitlines()
    assert len(out) == len(rows) == 8
    for line, row in zip(out, rows, strict=True):
        got = json.loads(line)
        assert got["ssim"] == pytest.approx(float(row["SSIM"]), abs=1e-3)
        assert got["marker_displacement_px"] == pytest.approx(float(row["Marker_Displacement"]), abs=0.1)
        assert got["in_contact"]


def test_unreadable_image_is_a_clear_error(tmp_path: Path) -> None:
    bad = tmp_path / "nope.png"
    bad.write_text("not an image")
    result = subprocess.run([str(TACTEX), "tactile", "contact-metrics", str(bad), str(bad)],
                            capture_output=True, text=True)
    assert result.returncode != 0 and "cannot read an image" in result.stderr
