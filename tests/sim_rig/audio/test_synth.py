"""Contact audio: hard vs soft, scraping speed, pouring pitch, streaming = offline, output range."""

from __future__ import annotations

import numpy as np
import pytest

from sim_rig.audio import AirColumn, ContactAudio, ContactEvent, material_for_shore00, render
from sim_rig.audio.features import dominant_frequency, spectral_centroid

FS = 44100


def impact(material: str, speed: float = 0.1, t: float = 0.01) -> ContactEvent:
    # A 50 g PLA peg (the MULSA packing peg) landing on the given surface.
    return ContactEvent(t, "impact", material, normal_speed_mps=speed, mass_kg=0.05, partner="pla")


def scrape(material: str, speed: float, seconds: float = 1.0, step: float = 0.01) -> list[ContactEvent]:
    return [ContactEvent(i * step, "scrape", material, normal_force_n=5.0, slip_speed_mps=speed,
                         duration_s=step, track="peg") for i in range(int(round(seconds / step)))]


def pour(fill_m: float, seconds: float = 1.0, cup: str = "paper_cup") -> list[ContactEvent]:
    air = AirColumn(height_m=0.10, radius_m=0.03, fill_m=fill_m)
    return [ContactEvent(i * 0.01, "bead", cup, normal_speed_mps=1.0, mass_kg=1e-4, radius_m=2e-3,
                         duration_s=0.01, rate_hz=300.0, air=air, partner="glass") for i in range(int(seconds * 100))]


def mixed_scene() -> list[ContactEvent]:
    events = [impact("pla", t=0.05), impact("sponge", t=0.4), impact("steel", speed=0.3, t=0.9)]
    events += [ContactEvent(0.2 + i * 0.01, "scrape", "pla", normal_force_n=4.0 + (i % 7) * 0.3,
                            slip_speed_mps=0.02 + 0.001 * i, duration_s=0.01, track="peg") for i in range(60)]
    events += [ContactEvent(0.6 + i * 0.01, "bead", "paper_cup", normal_speed_mps=1.0, mass_kg=1e-4, radius_m=2e-3,
                            duration_s=0.01, rate_hz=250.0, air=AirColumn(fill_m=0.001 * i), partner="glass")
               for i in range(50)]
    return sorted(events, key=lambda e: e.time_s)


def test_hard_impact_is_brighter_than_soft_impact() -> None:
    hard = render([impact("pla")], 0.3, seed=1, noise_floor_db=None)
    soft = render([impact("sponge")], 0.3, seed=1, noise_floor_db=None)
    c_hard, c_soft = spectral_centroid(hard, FS), spectral_centroid(soft, FS)
    assert c_hard > 500.0, c_hard
    assert c_soft < 100.0, c_soft
    assert np.abs(hard).max() > 100 * np.abs(soft).max()  # a click, not a thud


def test_hard_impact_stays_brighter_over_the_noise_floor() -> None:
    # The sponge thud sits mostly below the microphone's 20 Hz roll-off, so with the noise floor a
    # soft tap is near silence: still darker, and far quieter.
    hard = render([impact("pla")], 0.3, seed=1)
    soft = render([impact("sponge")], 0.3, seed=1)
    assert spectral_centroid(hard, FS) > 2 * spectral_centroid(soft, FS)
    assert np.abs(hard).max() > 100 * np.abs(soft).max()


def test_hard_scrape_is_brighter_than_soft_scrape() -> None:
    hard = render(scrape("pla", 0.05), 1.0, seed=1)
    soft = render(scrape("sponge", 0.05), 1.0, seed=1)
    assert spectral_centroid(hard, FS) > 10 * spectral_centroid(soft, FS)


@pytest.mark.parametrize("slow, fast", [(0.03, 0.06), (0.04, 0.1)])
def test_faster_scraping_raises_the_layer_tone(slow: float, fast: float) -> None:
    tones = []
    for speed in (slow, fast):
        y = render(scrape("pla", speed), 1.0, seed=2)
        tones.append(dominant_frequency(y[4410:], FS, fmin=80.0, fmax=1000.0))
        assert tones[-1] == pytest.approx(speed / 0.2e-3, rel=0.03)  # speed / layer pitch
    assert tones[1] > tones[0]


def test_air_column_pitch_rises_as_the_cup_fills() -> None:
    fills = [0.0, 0.02, 0.04, 0.06, 0.08]
    pitches = []
    for fill in fills:
        y = render(pour(fill), 1.0, seed=3)
        pitches.append(dominant_frequency(y, FS, fmin=200.0, fmax=5000.0, smooth_hz=50.0))
        expected = AirColumn(height_m=0.10, radius_m=0.03, fill_m=fill).resonance_hz()
        assert pitches[-1] == pytest.approx(expected, rel=0.05)
    assert all(b > a for a, b in zip(pitches, pitches[1:], strict=False)), pitches


def test_the_pile_damps_the_beads() -> None:
    rms = [float(np.sqrt(np.mean(render(pour(f), 1.0, seed=3) ** 2))) for f in (0.01, 0.04, 0.08)]
    assert rms[0] > rms[1] > rms[2]


def test_air_column_formula() -> None:
    air = AirColumn(height_m=0.1, radius_m=0.03)
    assert air.resonance_hz() == pytest.approx(343.0 / (4 * (0.1 + 0.62 * 0.03)))
    assert AirColumn(height_m=0.1, radius_m=0.03, fill_m=0.05).resonance_hz() > air.resonance_hz()


@pytest.mark.parametrize("chunk", [1024, 441, 4410, 37])
def test_streaming_in_chunks_equals_offline_render(chunk: int) -> None:
    events = mixed_scene()
    duration = 1.5
    n = int(duration * FS)
    offline = ContactAudio(seed=11).render(events, duration)
    stream = ContactAudio(seed=11)
    out, k, clock = [], 0, 0
    while clock < n:
        m = min(chunk, n - clock)
        while k < len(events) and events[k].time_s * FS < clock + m:  # add each event before its time
            stream.add(events[k])
            k += 1
        out.append(stream.read(m))
        clock += m
    np.testing.assert_array_equal(np.concatenate(out), offline)


def test_output_is_finite_float32_within_full_scale() -> None:
    events = mixed_scene() + [ContactEvent(0.5, "impact", "steel", normal_speed_mps=5.0, mass_kg=2.0, partner="steel")]
    y = render(sorted(events, key=lambda e: e.time_s), 1.5, seed=5)
    assert y.dtype == np.float32 and y.shape == (int(1.5 * FS),)
    assert np.isfinite(y).all()
    assert np.abs(y).max() <= 1.0
    assert np.abs(y).max() > 0.9  # the 2 kg steel hit saturates softly instead of wrapping


def test_deterministic_per_seed() -> None:
    events = mixed_scene()
    a, b = render(events, 1.0, seed=4), render(events, 1.0, seed=4)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, render(events, 1.0, seed=5))


def test_silence_is_the_noise_floor() -> None:
    y = ContactAudio(seed=0, noise_floor_db=-90.0).read(FS)
    assert np.sqrt(np.mean(y.astype(np.float64) ** 2)) == pytest.approx(10 ** (-90 / 20), rel=0.05)
    assert not ContactAudio(seed=0, noise_floor_db=None).read(FS).any()


def test_late_event_starts_at_the_read_position() -> None:
    synth = ContactAudio(seed=0, noise_floor_db=None)
    synth.read(4410)
    synth.add(impact("pla", t=0.0))  # 100 ms in the past
    y = synth.read(4410)
    assert np.abs(y[:50]).max() > 0.01


def test_event_times_are_relative_to_start_time() -> None:
    synth = ContactAudio(seed=0, noise_floor_db=None, start_time_s=10.0)
    synth.add(impact("pla", t=10.1))
    y = synth.read(FS // 5)
    onset = int(np.flatnonzero(np.abs(y) > 1e-4)[0])
    assert abs(onset - int(0.1 * FS)) <= 2
    assert synth.time_s == pytest.approx(10.2)


def test_faster_impacts_are_louder() -> None:
    peaks = [np.abs(render([impact("wood", speed=v)], 0.2, noise_floor_db=None)).max() for v in (0.05, 0.1, 0.2)]
    assert peaks[0] < peaks[1] < peaks[2]


def test_tapping_harder_shore00_objects_sounds_brighter() -> None:
    centroids = []
    for shore in (30, 60, 90):
        body = material_for_shore00(shore)
        tap = ContactEvent(0.01, "impact", body, normal_speed_mps=0.1, partner="pla", size_m=0.06)
        centroids.append(spectral_centroid(render([tap], 0.3, seed=0, noise_floor_db=None), FS))
    assert centroids[0] < centroids[1] < centroids[2], centroids


def test_event_validation() -> None:
    with pytest.raises(ValueError, match="duration"):
        ContactEvent(0.0, "scrape", "pla", normal_force_n=1.0, slip_speed_mps=0.1)
    with pytest.raises(ValueError, match="positive"):
        ContactEvent(0.0, "impact", "pla", normal_speed_mps=0.1, size_m=0.0)
    with pytest.raises(ValueError, match="AirColumn"):
        ContactEvent(0.0, "bead", "paper_cup", duration_s=0.01, rate_hz=100.0)
