from services.core import run
from services.orchestrator.service import main

if __name__ == "__main__":
    run("orchestrator", main)
