from services.core import run
from services.llm.service import main

if __name__ == "__main__":
    run("llm", main)
