from services.core import run
from services.segmentation.service import main

if __name__ == "__main__":
    run("segmentation", main)
