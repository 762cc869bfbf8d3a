from services.core import run
from services.safety.service import main

if __name__ == "__main__":
    run("safety", main)
