from services.core import run
from services.sensors.service import main

if __name__ == "__main__":
    run("sensors", main)
