"""The local Zenoh router: eclipse-zenoh in router mode, listening on `tcp/127.0.0.1:7447` by default."""

from __future__ import annotations

import logging
import signal
import threading

from pydantic import Field
from pydantic_settings import SettingsConfigDict

from services.core.lifecycle import die_with_supervisor
from services.core.logging import configure_logging
from services.core.session import open_session
from services.core.settings import DEFAULT_ROUTER, CoreSettings, EnvList

log = logging.getLogger(__name__)


class RouterSettings(CoreSettings):
    model_config = SettingsConfigDict(env_prefix="TACTEX_ROUTER_", extra="ignore")

    listen: EnvList = Field(default_factory=lambda: [DEFAULT_ROUTER])


def run_router(settings: RouterSettings | None = None) -> None:
    """Block until SIGINT/SIGTERM, routing for every client that connects."""
    die_with_supervisor()
    settings = settings or RouterSettings()
    configure_logging("router", settings.instance, settings.log_level, settings.log_format)
    core = CoreSettings(zenoh_mode="router", zenoh_listen=settings.listen, zenoh_connect=[],
                        robot_id=settings.robot_id, instance=settings.instance)
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    session = open_session(core)
    log.info("router listening", extra={"endpoints": settings.listen, "zid": str(session.zid())})
    try:
        stop.wait()
    finally:
        session.close()
        log.info("router stopped")
