"""Segmentation benchmark on held-out generated rig scenes of 1–6 objects: the shipped dense model and the
oracle (exact masks, the upper bound of the centroid method) on the same frames.

    python -m benchmarks.segmentation [--scenes 60] [--seed 9]   # writes docs/results/segmentation.md + .json

Per kind (kiwi included): mean IoU (missed objects count 0), centroid error in mm against the object's
visible-surface centroid, success rate (found with IoU ≥ 0.5 and within 5 mm); ms per frame on this CPU.
Targets: mIoU ≥ 0.90, centroid error ≤ 3 mm, success ≥ 0.97 per kind, ≤ 300 ms per frame.
Readable table, then the figures as one JSON object on the last line.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

from services.segmentation.evaluation import EvalConfig, report, run_evaluation  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=60)
    parser.add_argument("--seed", type=int, default=9, help="held-out scene seed (training renders use 0)")
    parser.add_argument("--backends", default="dense,oracle")
    parser.add_argument("--update-card", action="store_true", help="store the dense figures in the model card")
    args = parser.parse_args()
    backends = tuple(b.strip() for b in args.backends.split(",") if b.strip())
    report(run_evaluation(EvalConfig(backends=backends, scenes=args.scenes, seed=args.seed)),
           update_model_card=args.update_card)


if __name__ == "__main__":
    main()
