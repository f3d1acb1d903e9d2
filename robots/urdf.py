"""The URDF of the hexapod, generated from its parameters (robots/model.py): the rear segment is the
base, the backbone joint (pitch) carries the front segment, six 3-joint legs with sphere feet.
Inertias come from the primitive shapes."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from .model import LEGS, HexapodParams, Segment, Servo


def _box_inertia(m: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    return m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12


def _cyl_inertia(m: float, r: float, h: float) -> tuple[float, float, float]:
    """About the centre, cylinder axis along z."""
    side = m * (3 * r * r + h * h) / 12
    return side, side, m * r * r / 2


def _v(xs) -> str:
    return " ".join(f"{x:.6g}" for x in xs)


def _link(
    name: str,
    mass: float,
    inertia: tuple[float, float, float],
    geometry: str,
    xyz=(0, 0, 0),
    rpy=(0, 0, 0),
    collide: bool = True,
) -> str:
    origin = f'<origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/>'
    ixx, iyy, izz = inertia
    col = f"<collision>{origin}<geometry>{geometry}</geometry></collision>" if collide else ""
    return (
        f'<link name="{name}"><inertial>{origin}<mass value="{mass:.6g}"/>'
        f'<inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>'
        f"</inertial><visual>{origin}<geometry>{geometry}</geometry></visual>{col}</link>"
    )


def _cylinder(name: str, mass: float, radius: float, length: float, xyz, rpy=(0, 0, 0)) -> str:
    return _link(
        name,
        mass,
        _cyl_inertia(mass, radius, length),
        f'<cylinder radius="{radius}" length="{length}"/>',
        xyz,
        rpy,
    )


def _joint(
    name: str,
    kind: str,
    parent: str,
    child: str,
    xyz,
    axis=(0, 0, 1),
    limit: tuple[float, float] | None = None,
    servo: Servo | None = None,
) -> str:
    lim = ""
    if limit is not None and servo is not None:
        lo, hi = np.radians(limit)
        lim = (
            f'<limit lower="{lo:.6g}" upper="{hi:.6g}" effort="{servo.force:.6g}" '
            f'velocity="{servo.velocity:.6g}"/>'
        )
    ax = f'<axis xyz="{_v(axis)}"/>' if kind != "fixed" else ""
    return (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{_v(xyz)}" rpy="0 0 0"/>{ax}{lim}</joint>'
    )


def _leg_urdf(p: HexapodParams, leg: str, parent: str, mount: tuple[float, float, float]) -> Iterator[str]:
    lg, s = p.leg, (1.0 if leg[0] == "L" else -1.0)  # s: +1 left (+y), -1 right
    along_y = (math.pi / 2, 0, 0)  # cylinder axis z -> y
    # the segments: coxa and femur point outward (along ±y), the tibia down
    yield _cylinder(
        f"{leg}_coxa", lg.coxa_mass, lg.coxa_radius, lg.coxa_length, (0, s * lg.coxa_length / 2, 0), along_y
    )
    yield _cylinder(
        f"{leg}_femur",
        lg.femur_mass,
        lg.femur_radius,
        lg.femur_length,
        (0, s * lg.femur_length / 2, 0),
        along_y,
    )
    yield _cylinder(
        f"{leg}_tibia", lg.tibia_mass, lg.tibia_radius, lg.tibia_length, (0, 0, -lg.tibia_length / 2)
    )
    r = lg.foot_radius
    yield _link(f"{leg}_foot", lg.foot_mass, (0.4 * lg.foot_mass * r * r,) * 3, f'<sphere radius="{r}"/>')
    # axes give the paper's signs on both sides: TC + forward, CTr + up, FTi + outward
    joints = (
        ("TC", parent, "coxa", mount, (0, 0, -s), p.tc_limit),
        ("CTr", f"{leg}_coxa", "femur", (0, s * lg.coxa_length, 0), (s, 0, 0), p.ctr_limit),
        ("FTi", f"{leg}_femur", "tibia", (0, s * lg.femur_length, 0), (s, 0, 0), p.fti_limit),
    )
    for name, parent_link, child, xyz, axis, limit in joints:
        yield _joint(
            f"{leg}_{name}", "revolute", parent_link, f"{leg}_{child}", xyz, axis, limit, p.leg_servo
        )
    yield _joint(f"{leg}_foot_joint", "fixed", f"{leg}_tibia", f"{leg}_foot", (0, 0, -lg.tibia_length))


def urdf(p: HexapodParams) -> str:
    """The URDF of the model: base = rear segment, backbone joint (pitch) to the front segment."""

    def box(name: str, seg: Segment, xyz=(0, 0, 0)) -> str:
        return _link(
            name,
            seg.mass,
            _box_inertia(seg.mass, seg.length, seg.width, seg.height),
            f'<box size="{_v((seg.length, seg.width, seg.height))}"/>',
            xyz,
        )

    # the front segment's link frame sits on the backbone axis, its box ahead of it
    front_centre = p.backbone_gap + p.front.length / 2
    parts = [
        box("rear", p.rear),
        box("front", p.front, (front_centre, 0, 0)),
        # axis -y: a positive angle lifts the front segment
        _joint(
            "BJ",
            "revolute",
            "rear",
            "front",
            (p.rear.length / 2 + p.backbone_gap, 0, 0),
            (0, -1, 0),
            p.backbone_limit,
            p.backbone_servo,
        ),
    ]
    for leg in LEGS:
        side = 1.0 if leg[0] == "L" else -1.0
        if leg[1] == "1":
            parent, x, seg = "front", front_centre + p.front_leg_x, p.front
        else:
            parent, x, seg = "rear", (p.middle_leg_x if leg[1] == "2" else p.hind_leg_x), p.rear
        parts += _leg_urdf(p, leg, parent, (x, side * seg.width / 2, 0))
    return '<?xml version="1.0"?>\n<robot name="amos_wd06">' + "".join(parts) + "</robot>\n"
