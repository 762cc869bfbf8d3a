"""`python -m services.core.router_main`: the router as a process of its own."""

from services.core.router import run_router

if __name__ == "__main__":
    run_router()
