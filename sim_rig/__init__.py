"""The MuJoCo rig: the world every service runs against when no hardware is attached."""
