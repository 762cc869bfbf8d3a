"""Opening Zenoh sessions from settings, with retries while the router comes up."""

from __future__ import annotations

import logging
import time

import zenoh

from services.core.errors import ServiceUnavailable
from services.core.settings import CoreSettings

log = logging.getLogger(__name__)


def zenoh_config(settings: CoreSettings) -> zenoh.Config:
    return zenoh.Config.from_json5(settings.zenoh_config_json())


def open_session(settings: CoreSettings) -> zenoh.Session:
    """Open a session; in client mode retry until `connect_timeout_s` passes, then fail clearly."""
    deadline = time.monotonic() + settings.connect_timeout_s
    delay = 0.05
    while True:
        try:
            return zenoh.open(zenoh_config(settings))
        except zenoh.ZError as exc:
            if time.monotonic() + delay > deadline:
                raise ServiceUnavailable(
                    f"cannot reach the Zenoh router at {settings.zenoh_connect} "
                    f"after {settings.connect_timeout_s:g} s (is `tactex router` running?): {exc}"
                ) from exc
            log.debug("router not reachable yet, retrying", extra={"endpoints": settings.zenoh_connect})
            time.sleep(delay)
            delay = min(delay * 2, 0.5)
