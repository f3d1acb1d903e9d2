"""Where a picture of the robot is taken from (robots/render.py draws it; no pybullet here)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Camera:
    """The following camera: it looks at its target (the base) from ``distance`` m, turned
    ``yaw_deg`` about the world's vertical (0: from the robot's right side when it walks along
    +x; −: from behind) and ``pitch_deg`` (down −), through a lens of ``fov_deg`` (vertical)."""

    distance: float = 1.0
    yaw_deg: float = -30.0
    pitch_deg: float = -40.0
    fov_deg: float = 60.0
