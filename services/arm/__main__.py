"""`python -m services.arm`: the arm driver, primitives and probe as a service named "arm"."""
from services.arm.service import main
from services.core import run

if __name__ == "__main__":
    run("arm", main)
