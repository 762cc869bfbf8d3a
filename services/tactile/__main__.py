from services.core import run
from services.tactile.service import main

if __name__ == "__main__":
    run("tactile", main)
