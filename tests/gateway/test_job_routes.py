"""`/analyze`, `/jobs/{id}` and `WS /ws/jobs/{id}` through the orchestrator over Zenoh."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from websockets.asyncio.client import connect

from services.core import Node
from tests.conftest import Bus, wait_alive
from tests.gateway.conftest import Gateway, start_orchestrator

pytestmark = pytest.mark.slow


async def test_analyze_without_an_orchestrator_is_503(gateway: Gateway) -> None:
    response = await gateway.client.post("/analyze", json={"text": "which banana is ripest?"})
    assert response.status_code == 503
    assert response.json()["detail"]["code"] == "unavailable"
    assert "no orchestrator is running" in response.json()["detail"]["message"]


@pytest.mark.parametrize(("body", "loc"), [
    ({}, ["body", "text"]),
    ({"text": ""}, ["body", "text"]),
    ({"text": "hi", "camera": 3}, ["body", "camera"]),
    ({"text": "hi", "colour": "red"}, ["body", "colour"]),
])
async def test_invalid_requests_are_422_with_field_paths(gateway: Gateway, body: dict, loc: list) -> None:
    response = await gateway.client.post("/analyze", json=body)
    assert response.status_code == 422
    assert loc in [e["loc"] for e in response.json()["detail"]]


async def test_malformed_json_is_422(gateway: Gateway) -> None:
    response = await gateway.client.post("/analyze", content=b"{not json",
                                         headers={"content-type": "application/json"})
    assert response.status_code == 422


async def test_job_is_accepted_followed_and_fails_with_the_missing_services(
        bus: Bus, node: Node, gateway: Gateway, tmp_path: Path) -> None:
    start_orchestrator(bus, tmp_path)
    await wait_alive(node, "orchestrator")
    response = await gateway.client.post("/analyze", json={"text": "how hard is the lime?"})
    assert response.status_code == 202, response.text
    job_id = response.json()["job_id"]
    assert response.headers["location"] == f"/jobs/{job_id}"

    messages = []
    async with connect(f"{gateway.ws_url}/ws/jobs/{job_id}") as ws:
        async for raw in ws:  # the gateway closes the socket once the job has ended
            messages.append(json.loads(raw))
    assert messages[0]["type"] == "status"
    states = [messages[0]["job"]["state"]] + [m["event"]["state"] for m in messages[1:]]
    assert states[-1] == "failed"
    seqs = [m["event"]["seq"] for m in messages[1:]]
    assert seqs == sorted(seqs) and len(seqs) == len(set(seqs))

    job = (await gateway.client.get(f"/jobs/{job_id}")).json()
    assert job["state"] == "failed" and job["error"]["code"] == "unavailable"
    assert [j["job_id"] for j in (await gateway.client.get("/jobs")).json()["jobs"]] == [job_id]


async def test_unknown_job_is_404_over_http_and_websocket(
        bus: Bus, node: Node, gateway: Gateway, tmp_path: Path) -> None:
    start_orchestrator(bus, tmp_path)
    await wait_alive(node, "orchestrator")
    response = await gateway.client.get("/jobs/nope")
    assert response.status_code == 404 and response.json()["detail"]["code"] == "not_found"
    async with connect(f"{gateway.ws_url}/ws/jobs/nope") as ws:
        message = json.loads(await ws.recv())
    assert message == {"type": "error", "code": "not_found", "message": message["message"]}


@pytest.mark.parametrize("job_id", ["a%20b", "*", "a$b"])
async def test_job_socket_refuses_bad_ids(gateway: Gateway, job_id: str) -> None:
    async with connect(f"{gateway.ws_url}/ws/jobs/{job_id}") as ws:
        message = json.loads(await ws.recv())
    assert message["type"] == "error" and message["code"] == "bad_request"
