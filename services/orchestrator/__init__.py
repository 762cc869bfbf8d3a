"""Orchestrator: the job queue and the TactEx analysis pipeline (see `pipeline.py`)."""
