"""Closed-loop evaluation bookkeeping: per-variant figures, rows that accumulate per model, plots."""

from __future__ import annotations

import json

import pytest

from services.mulsa import evaluation
from services.mulsa.evaluation import EpisodeResult


def result(variant: str, success: bool, error: float | None = None, model: str = "mulsa") -> EpisodeResult:
    return EpisodeResult(model, "pouring" if error is not None else "packing", variant, 1, success, 50, 3.0, "done",
                         error, None, [{"table": 0.5, "audio": 0.2, "tactile": 0.3}] * 3, [20.0, 30.0, 40.0])


def test_packing_summary_counts_success_per_base() -> None:
    runs = [result("hard_slanted", True), result("hard_slanted", False), result("back_flat", True)]
    figures = evaluation.summary(runs, "packing")
    assert figures["success"] == {"hard_slanted": 0.5, "back_flat": 1.0}
    assert figures["episodes"] == {"hard_slanted": 2, "back_flat": 1}
    assert figures["inference_ms_median"] == 30.0
    assert figures["attention_mean"] == {"table": 0.5, "audio": 0.2, "tactile": 0.3}


def test_pouring_summary_is_mean_and_std_of_the_absolute_error() -> None:
    figures = evaluation.summary([result("60", True, 0.5), result("60", True, -1.5), result("110", False, 3.0)],
                                 "pouring")
    assert figures["pour_error_g"] == {"60": 1.0, "110": 3.0}
    assert figures["pour_error_std_g"]["60"] == pytest.approx(0.5)
    assert figures["pour_signed_error_g"] == {"60": -0.5, "110": 3.0}  # the bias: short (−) or over (+)


def test_row_names_tell_the_profile_and_the_prior_correction_apart() -> None:
    assert evaluation.row_name({"model": "mulsa", "profile": "cpu"}) == "mulsa"
    assert evaluation.row_name({"model": "mulsa", "profile": "paper"}) == "mulsa-paper"
    assert evaluation.row_name({"model": "lstm", "profile": "cpu"}, 1.0) == "lstm-prior1"
    assert evaluation.row_name({"model": "mulsa", "profile": "cpu"}, 0.5) == "mulsa-prior0.5"
    compliant = {"model": "mulsa", "profile": "cpu", "dataset_card": {"rig": {"arm_stiffness": 0.3}}}
    assert evaluation.arm_stiffness(compliant) == 0.3 and evaluation.arm_stiffness({"model": "v"}) == 1.0
    assert evaluation.row_name(compliant, 1.0) == "mulsa-arm0.3-prior1"


def test_results_of_several_models_accumulate(tmp_path) -> None:  # noqa: ANN001
    path = tmp_path / "mulsa.json"
    seated = evaluation.summary([result("back_flat", True)], "packing")
    first = evaluation.merge_results(path, "packing", "mulsa", seated)
    path.write_text(json.dumps({"command": "x", **first}))
    both = evaluation.merge_results(path, "packing", "v", evaluation.summary([result("back_flat", False)], "packing"))
    assert set(both["packing"]) == {"mulsa", "v"} and "command" not in both
    rows = evaluation.table_rows("packing", both["packing"])
    assert rows[0] == ("model", "back_flat", "episodes per base")
    assert rows[1:] == [("mulsa", "1.00", "1"), ("v", "0.00", "1")]


def test_cup_shift_spans_the_test_range_and_packing_has_none() -> None:
    shifts = {evaluation.cup_shift("pouring", "60", i) for i in range(20)}
    assert min(shifts) >= 0.005 and max(shifts) <= 0.010 and len(shifts) > 5
    assert evaluation.cup_shift("packing", "back_flat", 3) is None


def test_attention_plot_draws_one_panel_per_variant(tmp_path) -> None:  # noqa: ANN001
    out = evaluation.attention_plot([result("hard_slanted", True), result("back_flat", False)],
                                    tmp_path / "attention.png", "test")
    assert out is not None and out.stat().st_size > 5000


def test_a_row_name_is_checked_before_any_stack_starts(tmp_path) -> None:  # noqa: ANN001
    import asyncio

    from services.mulsa.policy.checkpoints import save_checkpoint
    from services.mulsa.policy.model import MulsaPolicy
    from tests.services.mulsa.policy.synthetic import small_config

    folder = tmp_path / "policy"
    save_checkpoint(folder, MulsaPolicy(small_config("v")), seed=0, command="tests", metrics={})
    with pytest.raises(ValueError, match="row name"):
        asyncio.run(evaluation.evaluate_model(folder, "packing", ("left_flat",), 1, tmp_path, 5, 10.0,
                                              row="mulsa arm/160"))
    with pytest.raises(ValueError, match="prior correction to 0"):  # no class counts, no dataset: refused early
        asyncio.run(evaluation.evaluate_model(folder, "packing", ("left_flat",), 1, tmp_path, 5, 10.0,
                                              prior_correction=1.0))
    assert not (tmp_path / "v").exists()  # no stack folder was made
