"""What the rig can put on the table: the produce catalogue, reference objects, and their meshes."""
