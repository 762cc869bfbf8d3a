"""The shared runtime every service is written on. A service is a coroutine taking a `Node`:

    from schemas.topics import SCALE_READING
    from services.core import Node, run

    async def main(node: Node) -> None:
        # declare responders and subscriptions before the first await: the service is announced
        # as alive once `main` first waits
        async for reading in node.subscribe(SCALE_READING, scale="table"):
            ...

    if __name__ == "__main__":
        run("my-service", main)
"""

from services.core.errors import (
    BadRequest,
    Cancelled,
    Conflict,
    InternalError,
    NotFound,
    RequestTimeout,
    ServiceError,
    ServiceUnavailable,
)
from services.core.node import Node
from services.core.pubsub import Publisher, Received, Subscriber
from services.core.runtime import run
from services.core.settings import CoreSettings

__all__ = [
    "BadRequest",
    "Cancelled",
    "Conflict",
    "CoreSettings",
    "InternalError",
    "Node",
    "NotFound",
    "Publisher",
    "Received",
    "RequestTimeout",
    "ServiceError",
    "ServiceUnavailable",
    "Subscriber",
    "run",
]
