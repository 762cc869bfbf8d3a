from services.core import run
from services.mulsa.service import main

if __name__ == "__main__":
    run("mulsa", main)
