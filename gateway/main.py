"""Builds the FastAPI app. The gateway is one node on the bus and talks to services only over Zenoh."""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from pathlib import Path

from fastapi import FastAPI
from fastapi.responses import RedirectResponse
from fastapi.staticfiles import StaticFiles

from gateway import errors
from gateway.monitor import ServiceMonitor
from gateway.routes import health, jobs, streams
from gateway.settings import GatewaySettings
from services.core import CoreSettings, Node

STATIC = Path(__file__).parent / "static"


def create_app(settings: GatewaySettings | None = None, core: CoreSettings | None = None) -> FastAPI:
    settings = settings or GatewaySettings()

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        node = Node("gateway", core or CoreSettings())
        monitor = ServiceMonitor(node)
        monitor.start()
        node.set_health_check(lambda: ("ok", {"url": f"http://{settings.host}:{settings.port}"}))
        app.state.node, app.state.monitor, app.state.settings = node, monitor, settings
        try:
            yield
        finally:
            await monitor.stop()
            node.close()

    app = FastAPI(title="TactEx gateway", version="0.1.0", lifespan=lifespan,
                  description="REST and WebSocket access to the TactEx platform's services.")
    errors.install(app)
    for module in (health, jobs, streams):
        app.include_router(module.router)
    app.mount("/console", StaticFiles(directory=STATIC, html=True), name="console")

    @app.get("/", include_in_schema=False)
    async def root() -> RedirectResponse:
        return RedirectResponse("/console/")

    return app
