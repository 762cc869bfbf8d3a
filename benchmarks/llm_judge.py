"""Language benchmark: parse → facts → answer → judge over generated scenes (seed §2.4.2, §3.3).

    python -m benchmarks.llm_judge                      # 120 scenes, rules writer, rule judge
    python -m benchmarks.llm_judge --scenes 200 --seed 1
    TACTEX_LLM_BACKEND=openai TACTEX_LLM_ENDPOINT=http://127.0.0.1:8080/v1 python -m benchmarks.llm_judge
    TACTEX_LLM_JUDGE_ENDPOINT=http://127.0.0.1:8080/v1 python -m benchmarks.llm_judge   # LLM-as-a-judge

Each scene (1–6 objects, the rig's seeded generator) gets a question in the style of Sc1–Sc4; the
parsed plan is compared with the expected one (parse accuracy), the facts a perfect pipeline would
report for the plan are answered, and the answer is scored 0–5 on accuracy, completeness and clarity.
A control row scores the same answers with front/back and left/right swapped: the judge must mark
those down, or its scores mean nothing. Prints a table, then one JSON object as the last line, and
writes docs/results/llm_judge.md and .json.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import re
import statistics
import time

from schemas.analysis import AnswerRequest
from services.core import ServiceError
from services.core import reports as results
from services.llm.answerer import Answerer, chat_client
from services.llm.evaluation import SCENARIOS, cases, facts_for
from services.llm.facts import facts_of
from services.llm.judge import ChatJudge, RuleJudge, Scores
from services.llm.parser import Parser
from services.llm.settings import LlmSettings

SEED_SCORES = {"accuracy": (4.19, 0.59), "completeness": (4.94, 0.24), "clarity": (4.92, 0.44)}  # seed §3.3
CRITERIA = ("accuracy", "completeness", "clarity")
_SWAP = {"front": "back", "back": "front", "left": "right", "right": "left"}


def swapped_regions(text: str) -> str:
    return re.sub(r"\b(front|back|left|right)\b", lambda m: _SWAP[m.group(1)], text)


def mean_std(values: list[float]) -> dict[str, float]:
    return {"mean": round(statistics.fmean(values), 2), "std": round(statistics.pstdev(values), 2)}


def cell(values: list[float]) -> str:
    return f"{statistics.fmean(values):.2f} ± {statistics.pstdev(values):.2f}" if values else "-"


async def run(n: int, seed: int, settings: LlmSettings) -> tuple[list[dict], dict]:
    parser, answerer = Parser(), Answerer(settings)
    rule_judge = RuleJudge(parser.vocabulary)
    judge = ChatJudge(chat_client(settings, settings.judge_endpoint, settings.judge_model), rule_judge) \
        if settings.judge_endpoint else None
    rows = []
    started = time.perf_counter()
    for case in cases(n, seed, parser.vocabulary):
        try:
            plan, parse_ok = parser.parse(case.question), None
            parse_ok = plan == case.expected
        except ServiceError:
            plan, parse_ok = case.expected, False  # the rest runs on the expected plan
        request = AnswerRequest(question=case.question, plan=plan, objects=facts_for(case.scene, plan))
        answer = await answerer.answer(request)
        facts = facts_of(request.objects)
        scores: Scores = (await judge.score(case.question, plan, facts, answer.text) if judge
                          else rule_judge.score(case.question, plan, facts, answer.text))
        control = rule_judge.score(case.question, plan, facts, swapped_regions(answer.text))
        rows.append({"scenario": case.scenario, "question": case.question, "parse_ok": parse_ok,
                     "objects": len(case.scene.objects), "backend": answer.backend, "text": answer.text,
                     "scores": {c: getattr(scores, c) for c in CRITERIA}, "notes": scores.notes,
                     "control_accuracy": control.accuracy})
    meta = {"seconds": round(time.perf_counter() - started, 2), "judge": judge.name if judge else rule_judge.name,
            "backend": answerer.backend}
    return rows, meta


def main() -> int:
    cli = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    cli.add_argument("--scenes", type=int, default=120, help="generated scenes (the seed used 100)")
    cli.add_argument("--seed", type=int, default=0)
    args = cli.parse_args()
    rows, meta = asyncio.run(run(args.scenes, args.seed, LlmSettings()))
    table = [("scenario", "scenes", "parse accuracy", "accuracy", "completeness", "clarity",
              "control accuracy (regions swapped)")]
    for scenario in (*SCENARIOS, "all"):
        part = [r for r in rows if scenario in (r["scenario"], "all")]
        table.append((scenario, str(len(part)), f"{sum(bool(r['parse_ok']) for r in part) / len(part):.3f}",
                      *(cell([r["scores"][c] for r in part]) for c in CRITERIA),
                      cell([r["control_accuracy"] for r in part])))
    table.append(("seed paper (LLM judge)", "100", "-", *(f"{m} ± {s}" for m, s in SEED_SCORES.values()), "-"))
    figures = {c: mean_std([r["scores"][c] for r in rows]) for c in CRITERIA}
    figures |= {"parse_accuracy": round(sum(bool(r["parse_ok"]) for r in rows) / len(rows), 4),
                "control_accuracy": mean_std([r["control_accuracy"] for r in rows]),
                "scenes": len(rows), "seed": args.seed, "objects_per_scene": mean_std([r["objects"] for r in rows]),
                "fallbacks": sum(r["backend"] != meta["backend"] for r in rows), **meta,
                "seed_paper": {c: {"mean": m, "std": s} for c, (m, s) in SEED_SCORES.items()}}
    failures = [f"- `{r['question']}`: {'; '.join(r['notes'])}" for r in rows if r["notes"] or not r["parse_ok"]]
    example = next(r for r in rows if r["scenario"] == "Sc2")
    notes = ("Scenes: `sim_rig.scene.generate` (1–6 objects), facts = true positions and Shore 00. "
             f"Answer backend: {meta['backend']}; judge: {meta['judge']}. The seed's scores come from an LLM judge "
             "(Llama-4-Maverick) of an LLM writer (DeepSeek-R1-Distill-Llama-70B); they are not the same measurement."
             f"\n\nExample ({example['scenario']}): `{example['question']}` → {example['text']}\n\n"
             + ("Cases with judge notes or a wrong parse:\n" + "\n".join(failures[:30]) if failures
                else "No case drew a judge note or a wrong parse."))
    print(results.format_table(table))
    results.save("llm_judge", table, figures, notes)
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
