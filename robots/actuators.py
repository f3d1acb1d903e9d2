"""The robot side of the motor commands: the controller's 18 commands m ∈ [−1, 1] onto the
AMOS-WD06 model's 19 joint targets in radians, in the robot's ``JOINT_NAMES`` order.

The joint windows are the robot model's, taken from their one definition (``JOINT_WINDOWS``,
``window_arrays``), so a graph names the block without restating them and the controller
(graphs/amos_wd06.yaml) knows no robot geometry. In a graph file: ``type: AMOSWD06Joints``,
wrapped by graphs/actuator_interface.yaml. Imports no pybullet: an open-loop run of the
controller and its actuator interface needs no physics.
"""

from __future__ import annotations

import numpy as np
from pydantic import BaseModel, Field, field_validator

from cpgflow.runtime import Block, In, Out, register

from .model import JOINT_NAMES, JOINT_WINDOWS, window_arrays

#: per leg position (front, middle, hind), per joint (TC, CTr, FTi): (angle at m = −1, at m = +1), deg
Windows = dict[str, dict[str, tuple[float, float]]]


def _joints(windows: Windows) -> dict[str, set[str]]:
    return {position: set(joints) for position, joints in windows.items()}


@register
class AMOSWD06Joints(Block):
    """Joint mapping onto the robot model's windows (spec §5, the final windows [D])::

        q = lo + (m + 1)/2·(hi − lo),    m clipped to [−1, 1]

    for each leg joint, (lo, hi) the window of its joint at its leg's position; then the backbone,
    held at ``backbone``. The same angle means the same motion on both sides: mirroring is the
    robot model's joint axes' job."""

    class Params(BaseModel):
        windows: Windows = Field(JOINT_WINDOWS, description="joint windows [deg]; default: the robot model's")
        backbone: float = Field(0.0, description="the held backbone joint angle [deg] ([G]: held still)")

        @field_validator("windows")
        @classmethod
        def _every_joint(cls, windows: Windows) -> Windows:
            if _joints(windows) != _joints(JOINT_WINDOWS):
                need = "; ".join(f"{pos}: {', '.join(w)}" for pos, w in JOINT_WINDOWS.items())
                raise ValueError(f"windows must give exactly these joints ({need})")
            return windows

    inputs = (
        In(
            "m",
            shape=(len(JOINT_NAMES) - 1,),
            range=(-1.0, 1.0),
            doc="motor commands, legs R1..L3 × TC, CTr, FTi",
        ),
    )
    outputs = (
        Out("targets", shape=(len(JOINT_NAMES),), unit="rad", doc="joint targets: " + ", ".join(JOINT_NAMES)),
    )

    def configure(self):
        lo, hi = window_arrays(self.windows)
        self._lo, self._half = lo, (hi - lo) / 2.0
        self._backbone = float(np.radians(self.backbone))

    def output(self, m):
        q = self._lo + (self.m.clip(m, -1.0, 1.0) + 1.0) * self._half
        return np.concatenate([q, self.m.zeros_like(q[..., :1]) + self._backbone], axis=-1)
