"""FastAPI dependencies as `Annotated` aliases, so route signatures read like prose."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, Request, WebSocket

from gateway.monitor import ServiceMonitor
from gateway.settings import GatewaySettings
from services.core import Node


def _state(conn: Request | WebSocket):  # noqa: ANN202 - starlette's State is untyped
    return conn.app.state


def get_node(request: Request) -> Node:
    return _state(request).node


def get_ws_node(websocket: WebSocket) -> Node:
    return _state(websocket).node


def get_monitor(request: Request) -> ServiceMonitor:
    return _state(request).monitor


def get_settings(request: Request) -> GatewaySettings:
    return _state(request).settings


def get_ws_settings(websocket: WebSocket) -> GatewaySettings:
    return _state(websocket).settings


NodeDep = Annotated[Node, Depends(get_node)]
WsNodeDep = Annotated[Node, Depends(get_ws_node)]
MonitorDep = Annotated[ServiceMonitor, Depends(get_monitor)]
SettingsDep = Annotated[GatewaySettings, Depends(get_settings)]
WsSettingsDep = Annotated[GatewaySettings, Depends(get_ws_settings)]
