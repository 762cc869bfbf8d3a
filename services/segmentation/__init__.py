"""Object segmentation and TactEx 3-D centroids (services/segmentation/README.md)."""
