"""Rig settings: the camera's rate, and the stream rates while the arm moves, follow the mode unless set."""

from __future__ import annotations

from sim_rig.settings import RigSettings


def test_realtime_keeps_full_rates_while_moving() -> None:
    settings = RigSettings(mode="realtime")
    assert settings.camera_hz_moving == settings.camera_hz == 30.0
    assert settings.tactile_hz_moving == settings.tactile_hz == 30.0


def test_fast_mode_slows_the_frames_while_moving_and_at_rest() -> None:
    settings = RigSettings(mode="fast")
    assert settings.camera_hz_moving == 1.0 and settings.tactile_hz_moving == 1.0
    assert settings.camera_hz == 10.0 and settings.tactile_hz == 10.0
    assert RigSettings(mode="fast", camera_hz=30.0).camera_hz == 30.0
    assert RigSettings(mode="fast", tactile_hz=30.0).tactile_hz == 30.0
    assert RigSettings(mode="fast", tactile_hz=0.5).tactile_hz_moving == 0.5


def test_rates_while_moving_can_be_set_and_never_exceed_what_was_asked() -> None:
    assert RigSettings(mode="fast", camera_hz_moving=30.0).camera_hz_moving == 30.0
    assert RigSettings(mode="fast", camera_hz=1.0).camera_hz_moving == 1.0
    assert RigSettings(mode="realtime", tactile_hz_moving=3.0).tactile_hz_moving == 3.0


def test_fast_mode_keeps_the_camera_slow_through_the_probes_short_rests() -> None:
    assert RigSettings(mode="realtime").camera_rest_after_s == 0.0
    assert RigSettings(mode="fast").camera_rest_after_s == 0.3
    assert RigSettings(mode="fast", camera_rest_after_s=0.0).camera_rest_after_s == 0.0
