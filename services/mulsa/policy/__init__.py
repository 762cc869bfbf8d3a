"""MULSA policies: per-modality encoders, multisensory self-attention fusion, baselines, training.

Real demonstrations come from `services.mulsa.datasets.samples.iter_samples` (one dict per control
step, the sample contract); `inputs.py` turns such a dict into model tensors, `registry.py` names every
model (MULSA and its baselines/ablations), `train.py` fits one and `checkpoints.py` stores it with a card.
"""
