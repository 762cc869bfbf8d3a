"""Tactile service: contact detection (SSIM + marker displacement), press sequences, hardness models."""
