"""Orchestrator settings. Env prefix `TACTEX_ORCHESTRATOR_`."""

from __future__ import annotations

from pathlib import Path

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict


class OrchestratorSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_ORCHESTRATOR_", extra="ignore")

    store_path: Path = Field(Path("var/orchestrator/jobs.sqlite3"), description="job store; survives restarts")
    max_queued: int = Field(100, ge=1, description="submissions beyond this are refused (conflict)")
    arm: str = "main"
    tactile_sensor: str = "gelsight"
    probe_timeout_s: float = Field(120.0, gt=0, description="one probe, wall time (a loaded machine slows the rig)")
    # The detected top is the median of the points within 4 mm of the highest, and the gel reports contact only
    # once pressed in: on Sc1-Sc4 (benchmarks.scenarios --scenes 10, debug log, 110 probes) contact came 0-3 mm
    # *below* the top (1 mm in 69), so from 5 mm up the first 5-8 search steps met only air; from 2 mm up, 2-5;
    # from 1 mm up, 1-4 (the same 1 mm grid, one step fewer; none of the 110 met the gel at 1 mm above).
    # A search that starts in contact starts again `TACTEX_ARM_SEARCH_BACKOFF_M` higher; a top misjudged by far
    # more still ends the guarded descent before the search at `contact_force_n`.
    probe_search_above_m: float = Field(0.001, ge=0, le=0.1, description="the probe's search starts this far above "
                                        "the detection's top (the arm's default, 30 mm, is for a target of unknown "
                                        "accuracy); each 1 mm step saved is ~0.25 s of robot time")
    probe_max_force_n: float = Field(25.0, gt=0, description="a probe aborts above this wrist force; 2 mm into an "
                                                         "unripe banana (Shore 00 ~88) takes ~15 N")
