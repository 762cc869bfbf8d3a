"""End to end: `tactex up` with the rig, a calibrated camera, `POST /analyze?wait=true` through the
gateway, the answer checked against the rig's truth (objects named, hardness, region words)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import httpx
import pytest
import yaml

from schemas.analysis import AnalysisAnswer
from schemas.rig import SceneLoad
from schemas.topics import RIG_SCENE_LOAD
from services.core.stack import TACTEX, Stack, local_stack
from services.llm.regions import region_of
from services.orchestrator.scenarios import ScenarioCase, grade
from sim_rig.scene import Scene, SceneObject

pytestmark = [pytest.mark.slow, pytest.mark.timeout(900)]  # calibration + a whole stack + two jobs: ~2–4 min

# The shipped CPU model reads single rig presses of fruit with an RMSE of 4.8 Shore 00, and some presses miss
# by ~15: docs/results/hardness.md, where ripe bananas read ~6 high. This test checks that the pipeline
# delivers the model's value for the right object. The hardness evaluation measures the model's accuracy.
HARDNESS_TOLERANCE = 20.0


def calibrate(workdir: Path) -> None:
    """Real hand-eye calibration on the rig (fewer poses than the benchmark's 40: still < 1 mm here)."""
    out = workdir / "calibration" / "camera_table_extrinsics.json"
    subprocess.run([str(TACTEX), "calibrate", "--poses", "12", "--resolution", "640x480", "--out", str(out)],
                   check=True, capture_output=True, timeout=600)


async def ask(stack: Stack, scene: Scene, question: str) -> AnalysisAnswer:
    await stack.node.call(RIG_SCENE_LOAD, SceneLoad(text=yaml.safe_dump(scene.model_dump(mode="json"))))
    async with httpx.AsyncClient(base_url=stack.gateway_url, timeout=600) as client:
        reply = await client.post("/analyze", params={"wait": "true"}, json={"text": question})
    assert reply.status_code == 200, reply.text
    job = reply.json()
    assert job["state"] == "succeeded", job
    return AnalysisAnswer.model_validate(job["answer"])


@pytest.fixture(scope="module")
def workdir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("e2e")
    calibrate(path)
    return path


async def test_one_object_and_two_of_a_kind_answered_from_the_rig(workdir: Path) -> None:
    lime_and_apple = Scene(name="e2e-one", seed=5, objects=[
        SceneObject(kind="lime", ripeness="ripe", x=-0.05, y=-0.36, yaw_deg=20),
        SceneObject(kind="apple", ripeness="ripe", x=-0.22, y=-0.56, yaw_deg=0)]).resolve()
    # The oracle segmenter (rig truth masks, TactEx centroids): this test is about the pipeline; how well
    # the trained segmenter does is benchmarks/segmentation.py's and benchmarks/scenarios.py's question.
    async with local_stack(workdir, robot="e2e", env={"TACTEX_SEGMENTATION_BACKEND": "oracle"}) as stack:
        answer = await ask(stack, lime_and_apple, "How hard is the lime?")
        truth = lime_and_apple.objects[0]
        (lime,) = [o for o in answer.objects if o.kind == "lime"]
        assert abs(lime.position_base.x - truth.x) < 0.01 and abs(lime.position_base.y - truth.y) < 0.01
        assert abs(lime.shore00 - truth.shore00) < HARDNESS_TOLERANCE, (lime.shore00, truth.shore00)
        assert "lime" in answer.text and "Shore 00" in answer.text and "apple" not in answer.text
        assert region_of(lime.position_base).name in answer.text

        bananas = Scene(name="e2e-two", seed=8, objects=[
            SceneObject(kind="banana", ripeness="unripe", x=-0.08, y=-0.38, yaw_deg=80),
            SceneObject(kind="banana", ripeness="overripe", x=-0.22, y=-0.58, yaw_deg=100),
            SceneObject(kind="lime", ripeness="ripe", x=0.02, y=-0.55, yaw_deg=0)]).resolve()
        case = ScenarioCase("Sc2", 8, bananas, "Which banana is the ripest?", ("banana_0", "banana_1"),
                            extreme="ripeness")
        scene_text = yaml.safe_dump(case.scene.model_dump(mode="json"))
        await stack.node.call(RIG_SCENE_LOAD, SceneLoad(text=scene_text))
        async with httpx.AsyncClient(base_url=stack.gateway_url, timeout=600) as client:
            job = (await client.post("/analyze", params={"wait": "true"}, json={"text": case.question})).json()
        graded = grade(case, AnalysisAnswer.model_validate(job["answer"]) if job.get("answer") else None,
                       str(job.get("error")), hardness_tolerance=HARDNESS_TOLERANCE)
        assert graded.success, (case.question, graded.failures, job.get("answer", {}).get("text"))
