"""Which label the dense backend gives each object, with and without its shape prior, on fresh scenes.

    python -m benchmarks.segmentation_labels [--scenes 100] [--seed 10]   # docs/results/segmentation_labels.*

An object counts as named when the detection overlapping it most (IoU ≥ 0.5) carries its kind and passes
the service's score threshold. Both arms run on the same frames; the prior is the model folder's
`shape_prior.json` (`tactex train segmentation-shape`), and with it the split of touching objects. Seed 10
by default: the scenes `benchmarks.segmentation` grades (seed 9) were looked at while the prior was designed.
Readable table, then the figures as one JSON object on the last line.
"""

from __future__ import annotations

import argparse
import json
import os
from collections import Counter

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

from services.core import reports  # noqa: E402
from services.segmentation.backends import BackendContext, make_backend  # noqa: E402
from services.segmentation.evaluation import MATCH_IOU, render_frame  # noqa: E402
from services.segmentation.metrics import mask_iou  # noqa: E402
from services.segmentation.settings import SegmentationSettings  # noqa: E402
from sim_rig.objects.catalogue import PRODUCE  # noqa: E402

ARMS = {"colour only": False, "colour + shape prior": True}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=10, help="held-out scene seed (training renders use 0)")
    args = parser.parse_args()
    backends = {arm: make_backend("dense", BackendContext(SegmentationSettings(shape_prior=on)))
                for arm, on in ARMS.items()}
    total: Counter[str] = Counter()
    named: dict[str, Counter[str]] = {arm: Counter() for arm in ARMS}
    confusions: dict[str, list[str]] = {arm: [] for arm in ARMS}
    labels, depth_frames = sorted(PRODUCE), SegmentationSettings().depth_frames
    for index in range(args.scenes):
        frame = render_frame(args.seed, index, depth_frames)
        found = {arm: b.detect(frame.rgb, frame.depth, labels, frame.camera) for arm, b in backends.items()}
        for k, kind in enumerate(frame.kinds):
            total[kind] += 1
            mask = frame.instances == k + 1
            for arm, detections in found.items():
                best = max(detections, key=lambda d: mask_iou(d.mask, mask), default=None)
                if best is not None and mask_iou(best.mask, mask) >= MATCH_IOU and best.label == kind:
                    named[arm][kind] += 1
                else:
                    confusions[arm].append(f"scene {index}: {kind} -> {best.label if best else 'nothing'}")
    kinds = sorted(total)
    rows = [("kind", "objects", *ARMS)]
    rows += [(kind, str(total[kind]), *(f"{named[arm][kind]}/{total[kind]}" for arm in ARMS)) for kind in kinds]
    rows.append(("ALL", str(sum(total.values())), *(f"{sum(named[arm].values())}/{sum(total.values())}"
                                                     for arm in ARMS)))
    figures = {"scenes": args.scenes, "seed": args.seed, "objects": sum(total.values()),
               "named": {arm: round(sum(named[arm].values()) / sum(total.values()), 4) for arm in ARMS},
               "min_named_per_kind": {arm: round(min(named[arm][k] / total[k] for k in kinds), 4) for arm in ARMS},
               "missed": {arm: confusions[arm] for arm in ARMS}}
    notes = "Missed or misnamed: " + "; ".join(f"**{arm}**: {', '.join(c) or 'none'}" for arm, c in confusions.items())
    reports.save("segmentation_labels", rows, figures, notes + "\n\n" + __doc__.split("\n\n")[2].replace("\n", " "))
    print(reports.format_table(rows))
    print(notes)
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
