"""Typed bus errors → HTTP answers with the same code and message."""

from __future__ import annotations

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse

from services.core import ServiceError

HTTP_STATUS = {
    "bad_request": 400,
    "not_found": 404,
    "conflict": 409,
    "cancelled": 409,
    "unavailable": 503,
    "timeout": 504,
    "internal": 502,  # a service behind the gateway failed
}


async def _service_error(_: Request, exc: ServiceError) -> JSONResponse:
    body = {"detail": {"code": exc.code, "message": exc.message, "service": exc.service, **exc.details}}
    return JSONResponse(status_code=HTTP_STATUS.get(exc.code, 502), content=body)


def install(app: FastAPI) -> None:
    app.add_exception_handler(ServiceError, _service_error)
