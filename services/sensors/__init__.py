"""Sensor drivers → canonical sensor topics. A backend per device kind (sim, realsense, gelsight,
microphone, scale) yields canonical messages; the service publishes them, keeps the depth history and
the audio ring buffer, and stores the camera extrinsics."""
