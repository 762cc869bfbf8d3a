"""The hardness sweep presses hardness-arm's own reference-shape presses, only at the sweep's Shore 00."""

from __future__ import annotations

from collections import Counter
from dataclasses import replace

from benchmarks.hardness_sweep import GENERATOR, SWEEP_SEED, sweep_specs
from services.tactile.datasets import generators
from sim_rig.objects.catalogue import REFERENCE_SHAPES


def test_sweep_specs_are_the_generator_s_presses_at_the_asked_hardness() -> None:
    specs = sweep_specs([20.0, 95.0], presses=2)
    assert Counter((s.kind, s.shore00) for s in specs) == {(k, h): 2 for k in REFERENCE_SHAPES for h in (20.0, 95.0)}
    planned = generators.get(GENERATOR)
    for spec in specs:
        assert spec.params["shore00"] == spec.shore00
        original = planned.plan(spec.index, SWEEP_SEED)
        assert spec == replace(original, shore00=spec.shore00, params={**original.params, "shore00": spec.shore00})
    assert len({s.index for s in specs}) == len(specs)  # each press placed anew
