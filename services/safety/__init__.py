"""Force watchdog: an independent process that e-stops the arm when the wrist force is too high."""
