"""ContactAudio: a streaming contact-microphone synthesiser driven by contact events.

Every event becomes a force signal (N) written ahead into the excitation buffer of the body that rings
(a "voice": that body's modal bank; for a cup being filled, plus the air column's resonance, a broad
mode that band-passes every bead click). `read(n)` runs the voices over the next n samples, adds the
microphone's noise floor and soft-limits to [−1, 1]. The microphone signal is g_direct·F(t) (the force
reaching the mount; the dull thud of a soft impact) plus the modes the force excites (the ring of a
hard one).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from sim_rig.audio.events import ContactEvent, air_column_hz
from sim_rig.audio.materials import Material, get_material
from sim_rig.audio.modal import Highpass, ModalBank, effective_modulus, half_sine_pulses, hertz_contact_time
from sim_rig.audio.texture import PERIOD_M, surface_profile

BLOCK = 1024  # internal grid (23 ms): per-block Python cost stays small, p^(−B) stays finite
NOISE_BLOCKS = 16
AIR_REF_HZ = 700.0  # the air column's `air_gain` is its peak response at this resonance
FILL_STEP_M = 0.5e-3  # fill heights are quantised so a pour reuses voices instead of making one per step
_SIZE_GAIN_LIMIT = 64.0


@dataclass
class _Voice:
    bank: ModalBank
    direct: float  # full scale per N reaching the microphone directly
    excitation: dict[int, np.ndarray] = field(default_factory=dict)  # block index → force (N)


@dataclass
class _Track:
    end: int  # absolute sample where the last segment ended
    force: float
    speed: float
    position_m: float


class ContactAudio:
    """Contact-microphone audio from contact events: `add` events, pull samples with `read`.

    Deterministic per seed: the same events added in the same order give the same samples bit for bit,
    whatever the chunk sizes passed to `read` (so `render` reproduces a streamed recording). Event
    times are seconds since `start_time_s`; an event earlier than the samples already read starts at
    the read position instead.
    """

    def __init__(self, sample_rate: int = 44100, seed: int = 0, noise_floor_db: float | None = -90.0,
                 direct_gain: float = 0.004, start_time_s: float = 0.0, highpass_hz: float | None = 20.0) -> None:
        self.sample_rate = int(sample_rate)
        self.highpass_hz = highpass_hz
        # Contact microphones do not pass DC: a piezo into its preamp rolls off below a few tens of Hz.
        self._highpass = None if highpass_hz is None else Highpass(highpass_hz, self.sample_rate, BLOCK)
        self.seed = int(seed)
        self.noise_floor_db = noise_floor_db
        self.direct_gain = float(direct_gain)
        self.start_time_s = float(start_time_s)
        self._noise_sigma = 0.0 if noise_floor_db is None else 10.0 ** (noise_floor_db / 20.0)
        # Separate streams: noise is drawn per block in order, events draw in add() order, so the two
        # never depend on how adds and reads interleave.
        self._noise_rng = np.random.default_rng([self.seed, 0])
        self._event_rng = np.random.default_rng([self.seed, 1])
        self._clock = 0  # samples read so far
        self._block_start = 0
        self._noise_pool: list[np.ndarray] = []
        self._noise = self._draw_noise()
        self._voices: dict[tuple, _Voice] = {}
        self._order: list[tuple] = []
        self._tracks: dict[str, _Track] = {}
        self._touched: set[tuple] = set()  # voices run in the current block

    @property
    def time_s(self) -> float:
        """Time of the next sample to be read, in event time."""
        return self.start_time_s + self._clock / self.sample_rate

    # ----------------------------------------------------------------- events

    def add(self, event: ContactEvent) -> None:
        """Schedule one contact event (its sound may run past the samples read so far)."""
        start = max((event.time_s - self.start_time_s) * self.sample_rate, float(self._clock))
        if event.kind == "impact":
            self._add_impact(event, start)
        elif event.kind == "scrape":
            self._add_scrape(event, start)
        else:
            self._add_beads(event, start)

    def extend(self, events: Iterable[ContactEvent]) -> None:
        for event in events:
            self.add(event)

    def _add_impact(self, ev: ContactEvent, start: float) -> None:
        body = get_material(ev.material)
        other = get_material(ev.partner) if ev.partner is not None else body
        e_star = effective_modulus(body, other)
        speed = ev.normal_speed_mps
        duration = float(hertz_contact_time(ev.mass_kg, ev.radius_m, e_star, speed if speed > 0 else 0.1))
        restitution = min(body.restitution, other.restitution)
        # Momentum change from the approach speed; with only a force known, a half-sine of that peak.
        impulse = ((1.0 + restitution) * ev.mass_kg * speed if speed > 0
                   else 2.0 / np.pi * ev.normal_force_n * duration)
        index, value = half_sine_pulses(np.array([start / self.sample_rate]), np.array([duration]),
                                        np.array([impulse * ev.gain]), self.sample_rate)
        self._write_pulses(self._voice(body, ev.size_m), index, value)

    def _add_scrape(self, ev: ContactEvent, start: float) -> None:
        body = get_material(ev.material)
        fs = self.sample_rate
        n = max(int(round(ev.duration_s * fs)), 1)
        s0 = int(round(start))
        key = ev.track or body.name
        track = self._tracks.get(key)
        if track is not None and abs(s0 - track.end) <= 1:
            s0 = max(track.end, self._clock)  # continue the slide seamlessly
            f_prev, v_prev, pos = track.force, track.speed, track.position_m
        else:  # a new slide: force ramps up from zero over the first step
            f_prev, v_prev = 0.0, ev.slip_speed_mps
            pos = track.position_m if track is not None else 0.0
        dur = n / fs
        tau = np.arange(n, dtype=np.float64) * (1.0 / fs)
        # Force and speed ramp linearly across the step; the path integrates the speed ramp.
        df = (ev.normal_force_n - f_prev) / dur
        dv = (ev.slip_speed_mps - v_prev) / (2.0 * dur)
        path = tau * dv
        path += v_prev
        path *= tau
        path += pos
        signal = surface_profile(body, path, self.seed)
        force = tau * df
        force += f_prev
        signal *= force
        signal *= ev.gain * body.roughness
        self._write(self._voice(body, ev.size_m), s0, signal)
        end_pos = (pos + (v_prev + ev.slip_speed_mps) / 2 * dur) % PERIOD_M
        self._tracks[key] = _Track(end=s0 + n, force=ev.normal_force_n, speed=ev.slip_speed_mps, position_m=end_pos)

    def _add_beads(self, ev: ContactEvent, start: float) -> None:
        cup = get_material(ev.material)
        bead = get_material(ev.partner) if ev.partner is not None else get_material("glass")
        air = ev.air
        assert air is not None  # checked by ContactEvent
        # Quantised fill: a pour reuses one voice per 0.5 mm instead of making one per control step.
        fill = round(air.fill_m / FILL_STEP_M) * FILL_STEP_M
        fill_fraction = min(max(fill / air.height_m, 0.0), 1.0)
        rng = self._event_rng
        count = int(rng.poisson(max(ev.rate_hz, 0.0) * ev.duration_s))
        if count == 0:
            return
        times = (start + np.sort(rng.uniform(0.0, ev.duration_s * self.sample_rate, count))) / self.sample_rate
        masses = ev.mass_kg * rng.lognormal(0.0, 0.25, count)
        speeds = np.maximum(ev.normal_speed_mps, 0.05) * rng.lognormal(0.0, 0.15, count)
        # Once a pile covers the bottom, beads land on beads: a nearly inelastic contact whose impulse
        # the pile partly absorbs before it reaches the wall (and the pile damps the wall's modes).
        on_pile = fill_fraction > 0.02
        target = bead if on_pile else cup
        e_star = effective_modulus(bead, target)
        durations = hertz_contact_time(masses, ev.radius_m, e_star, speeds)
        if on_pile:
            restitution = air.pile_restitution
            transmitted = 1.0 - air.pile_absorption * fill_fraction
        else:
            restitution, transmitted = min(bead.restitution, cup.restitution), 1.0
        impulses = (1.0 + restitution) * transmitted * masses * speeds * ev.gain
        index, value = half_sine_pulses(times, durations, impulses, self.sample_rate)
        size = ev.size_m if ev.size_m is not None else air.height_m
        f0 = air_column_hz(air.height_m - fill, air.radius_m)
        voice = self._voice(cup, size, air.pile_loss * fill_fraction, (f0, air.q, air.air_gain))
        self._write_pulses(voice, index, value)

    # ----------------------------------------------------------------- voices and buffers

    def _voice(self, body: Material, size_m: float | None, extra_loss: float = 0.0,
               air: tuple[float, float, float] | None = None) -> _Voice:
        """The voice of a body (created on first use); `air` is (f₀, Q, peak gain) of a cup's air column."""
        size = body.ref_size_m if size_m is None else float(size_m)
        key = (body.name, round(size, 6), round(extra_loss, 5), *(() if air is None else air))
        voice = self._voices.get(key)
        if voice is None:
            freqs = body.modes_at(size)
            decay = np.pi * freqs * (body.loss + extra_loss)
            # Smaller bodies have less modal mass (∝ size³), so the same impulse rings louder.
            size_gain = float(np.clip((body.ref_size_m / size) ** 3, 1 / _SIZE_GAIN_LIMIT, _SIZE_GAIN_LIMIT))
            gains = body.mobility * size_gain * np.asarray(body.mode_amps, dtype=np.float64)
            if air is not None:
                # The air column: a broad mode at f₀ (a band-pass on every click). Its energy per click
                # (a²/4d) is the same at every fill, so loudness falls only through the pile's damping
                # while the pitch carries the fill; `peak` is its peak response (a = 2·d·|H|) at 700 Hz.
                f0, q, peak = air
                d0 = np.pi * f0 / q
                freqs, decay = np.append(freqs, f0), np.append(decay, d0)
                gains = np.append(gains, 2.0 * peak * np.sqrt(d0 * np.pi * AIR_REF_HZ / q))
            bank = ModalBank(freqs, decay, gains, self.sample_rate, BLOCK)
            voice = self._voices[key] = _Voice(bank=bank, direct=self.direct_gain)
            self._order = sorted(self._voices)  # fixed summation order, whatever the creation order
        return voice

    def _write(self, voice: _Voice, first: int, values: np.ndarray) -> None:
        """Add a force signal starting at absolute sample `first` into the voice's block buffers."""
        pos, end = first, first + values.size
        while pos < end:
            block, j = divmod(pos, BLOCK)
            take = min(BLOCK - j, end - pos)
            buf = voice.excitation.get(block)
            if buf is None:
                buf = voice.excitation[block] = np.zeros(BLOCK)
            buf[j:j + take] += values[pos - first:pos - first + take]
            pos += take

    def _write_pulses(self, voice: _Voice, index: np.ndarray, value: np.ndarray) -> None:
        # add() never starts an event before the read position, so every index is still ahead of it.
        first = int(index.min())
        self._write(voice, first, np.bincount(index - first, weights=value))

    # ----------------------------------------------------------------- audio

    def _draw_noise(self) -> np.ndarray:
        """The next block of microphone noise (drawn NOISE_BLOCKS at a time, always in block order)."""
        if self._noise_sigma == 0.0:
            return np.zeros(BLOCK)
        if not self._noise_pool:
            draw = self._noise_rng.standard_normal(NOISE_BLOCKS * BLOCK) * self._noise_sigma
            self._noise_pool = list(draw.reshape(NOISE_BLOCKS, BLOCK))[::-1]
        return self._noise_pool.pop()

    def read(self, n_samples: int) -> np.ndarray:
        """The next `n_samples` of microphone signal: float32 mono in [−1, 1]."""
        out = np.empty(int(n_samples), dtype=np.float32)
        done = 0
        while done < out.size:
            block = self._block_start // BLOCK
            j0 = self._clock - self._block_start
            n = min(out.size - done, BLOCK - j0)
            mix = np.zeros(n)
            sounding = False
            for key in self._order:
                voice = self._voices[key]
                buf = voice.excitation.get(block)
                if buf is None and voice.bank.idle:
                    continue  # exactly zero: skipping changes nothing
                self._touched.add(key)
                sounding = True
                x = None if buf is None else buf[j0:j0 + n]
                y = voice.bank.process(x, j0, n)
                if x is not None:
                    y += voice.direct * x
                mix += y
            if self._highpass is not None and (sounding or not self._highpass.idle):
                mix = self._highpass.process(mix, j0)  # idle and silent: exactly zero either way
            mix += self._noise[j0:j0 + n]
            out[done:done + n] = _soft_clip(mix)
            done += n
            self._clock += n
            if self._clock - self._block_start == BLOCK:
                self._end_block(block)
        return out

    def _end_block(self, block: int) -> None:
        removed = False
        for key in self._touched:  # an untouched voice is idle: its end of block changes nothing
            voice = self._voices[key]
            voice.bank.end_block()
            voice.excitation.pop(block, None)
            if voice.bank.idle and not voice.excitation:
                del self._voices[key]
                removed = True
        self._touched.clear()
        if removed:
            self._order = sorted(self._voices)
        if self._highpass is not None and not self._highpass.idle:
            self._highpass.end_block()
        self._block_start += BLOCK
        self._noise = self._draw_noise()
        if self._tracks:
            stale = self._clock - self.sample_rate
            self._tracks = {k: t for k, t in self._tracks.items() if t.end >= stale}

    def render(self, events: Iterable[ContactEvent], duration_s: float) -> np.ndarray:
        """Offline: a fresh synthesiser with these settings, all events added in order, one read."""
        fresh = ContactAudio(self.sample_rate, self.seed, self.noise_floor_db, self.direct_gain, self.start_time_s,
                             self.highpass_hz)
        fresh.extend(events)
        return fresh.read(int(round(duration_s * self.sample_rate)))


def render(events: Iterable[ContactEvent], duration_s: float, sample_rate: int = 44100, seed: int = 0,
           noise_floor_db: float | None = -90.0) -> np.ndarray:
    """One-call offline rendering (see ContactAudio.render)."""
    return ContactAudio(sample_rate, seed, noise_floor_db).render(events, duration_s)


def _soft_clip(x: np.ndarray, knee: float = 0.9) -> np.ndarray:
    """Identity below the knee, a tanh shoulder to ±1 above it: loud hits saturate like a preamp."""
    if x.size == 0 or (x.max() <= knee and x.min() >= -knee):
        return x
    mag = np.abs(x)
    over = knee + (1.0 - knee) * np.tanh((mag - knee) / (1.0 - knee))
    return np.where(mag > knee, np.sign(x) * over, x)
