"""`python -m gateway`: serve the gateway with uvicorn."""

import uvicorn

from gateway.main import create_app
from gateway.settings import GatewaySettings
from services.core import CoreSettings
from services.core.lifecycle import die_with_supervisor
from services.core.logging import configure_logging


def main() -> None:
    die_with_supervisor()
    settings, core = GatewaySettings(), CoreSettings()
    configure_logging("gateway", core.instance, core.log_level, core.log_format)
    # Short graceful shutdown: open WebSockets must not hold a stop beyond the 2 s budget.
    uvicorn.run(create_app(settings, core), host=settings.host, port=settings.port, log_config=None,
                timeout_graceful_shutdown=1, ws="websockets-sansio", loop="uvloop")


if __name__ == "__main__":
    main()
