"""Pictures of the hexapod, headless: a following camera in a world of the renderer's own.

A :class:`Renderer` builds the robot and its world into a pybullet client of its own (DIRECT, no
physics is stepped) and draws a pose into it: the base's position and orientation, the 19 joint
angles and the predators' poses, one flat vector (:func:`pose_of`, layout :data:`BASE`,
:data:`ORIENTATION`, :data:`JOINTS`, then 7 numbers per predator). So a picture never touches the
physics of a run: a :class:`PoseLog` records the poses while the run goes (about 10 µs per tick),
and renderers in other processes draw them afterwards, in parallel.

Two pybullet renderers: the EGL renderer plugin (OpenGL; on Mesa's software llvmpipe about
45 ms per 640×360 frame of the parcours) where it loads, else the TinyRenderer (about 150 ms).
The plugin draws only bodies created after it loaded, which is why the renderer's client is its
own. Both draw the colours given here (EGL would draw the robot's links in random colours), the
terrain with its checker board of 1 m squares, which shows how far the robot went.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import os
import pkgutil
import subprocess
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet
import pybullet_data

from . import worlds as _worlds
from .camera import Camera
from .hexapod import Hexapod
from .model import N_JOINTS, HexapodParams

#: the renderers: ``auto`` tries EGL, then falls back to the TinyRenderer
RENDERERS = ("auto", "egl", "tiny")
#: the renderers as the output names them ("... renderer"): pybullet's EGL plugin, its TinyRenderer
NAMES = {"egl": "EGL (OpenGL)", "tiny": "Tiny (software)"}

#: a pose vector: base position (m), base orientation quaternion (x, y, z, w), joint angles (rad,
#: command order), then per predator its position and quaternion
BASE, ORIENTATION, JOINTS = slice(0, 3), slice(3, 7), slice(7, 7 + N_JOINTS)
ROBOT_SIZE = 7 + N_JOINTS

_LIBC = ctypes.CDLL(None)

_COLOURS = {
    "body": (0.85, 0.45, 0.15, 1.0),
    "leg": (0.80, 0.80, 0.82, 1.0),
    "foot": (0.15, 0.15, 0.15, 1.0),
    "terrain": (0.78, 0.74, 0.62, 1.0),
    "predator": (0.75, 0.10, 0.10, 1.0),
}


def pose_of(robot: Hexapod) -> np.ndarray:
    """The pose vector of ``robot`` now (see the module): what a picture of it needs."""
    pos, orn = robot.base_pose()
    q, _, _ = robot.joint_states()
    parts = [pos, orn, q]
    for body in robot.env.predator_ids:
        p, o = pybullet.getBasePositionAndOrientation(body, physicsClientId=robot.cid)
        parts += [p, o]
    return np.concatenate(parts)


@dataclass(frozen=True)
class Poses:
    """A run's poses: ``t`` (s), one row of ``pose`` per time (see the module), in ``world``,
    of the robot of ``params``."""

    t: np.ndarray
    pose: np.ndarray
    world: _worlds.World
    params: HexapodParams

    def save(self, path: str | Path) -> None:
        with open(path, "wb") as fh:  # a file object: np.savez adds no suffix
            np.savez_compressed(
                fh,
                t=self.t,
                pose=self.pose.astype(np.float32),
                world=np.array(self.world.model_dump_json()),
                params=np.array(self.params.model_dump_json()),
            )

    @classmethod
    def load(cls, path: str | Path) -> Poses:
        with np.load(path) as z:
            return cls(
                z["t"],
                z["pose"].astype(float),
                _worlds.World.model_validate_json(str(z["world"])),
                HexapodParams.model_validate_json(str(z["params"])),
            )


class PoseLog:
    """Records the pose of ``robot`` now and after every control tick (a robot observer); saved
    and restored with the robot, so a restored run's log goes back with it."""

    def __init__(self, robot: Hexapod):
        self.world, self.params = robot.world, robot.params
        self._t: list[float] = [robot.time]
        self._pose: list[np.ndarray] = [pose_of(robot)]
        robot.add_observer(self)

    def __call__(self, robot: Hexapod) -> None:
        self._t.append(robot.time)
        self._pose.append(pose_of(robot))

    def save_state(self) -> int:
        return len(self._t)

    def restore_state(self, n: int) -> None:
        del self._t[n:], self._pose[n:]

    def poses(self) -> Poses:
        return Poses(np.array(self._t), np.array(self._pose), self.world, self.params)


@contextlib.contextmanager
def quiet_c_output() -> Iterator[None]:
    """Silence what the C side writes to stdout and stderr (the EGL plugin tells of its OpenGL
    context on loading, on the first picture and on closing); Python's errors still raise."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 1)
            os.dup2(null.fileno(), 2)
        yield
    finally:
        _LIBC.fflush(None)  # C's buffered output, written while it pointed nowhere
        for fd, copy in zip((1, 2), saved):
            os.dup2(copy, fd)
            os.close(copy)


class _Scene(Hexapod):
    """The robot in its world, in a client with the EGL plugin loaded before any body (if asked
    and it loads): a renderer's model, never stepped."""

    def __init__(self, world, params: HexapodParams, egl: bool):
        self._want_egl, self.plugin = egl, -1
        super().__init__(world, params)

    def _connect(self, gui: bool) -> int:
        cid = super()._connect(False)
        loader = pkgutil.get_loader("eglRenderer") if self._want_egl else None
        if loader is not None:
            with quiet_c_output():
                self.plugin = pybullet.loadPlugin(
                    loader.get_filename(),  # type: ignore[attr-defined]
                    "_eglRendererPlugin",
                    physicsClientId=cid,
                )
        if self.plugin >= 0:
            # EGL draws no collision-only plane, so the world's floor gets pybullet's checkered
            # plane to show it; and first: the plugin crashes (SIGSEGV) when a body without a
            # visual shape is the first it sees (the floor of a world without terrain)
            self.floor_visual = pybullet.loadURDF(
                os.path.join(pybullet_data.getDataPath(), "plane.urdf"), [0, 0, -100], physicsClientId=cid
            )
        return cid

    def _build(self, cid: int, sensors, seed: int) -> None:
        super()._build(cid, sensors, seed)
        if self.plugin >= 0:
            (_, _, z), _ = pybullet.getBasePositionAndOrientation(self.env.floor_id, physicsClientId=cid)
            pybullet.resetBasePositionAndOrientation(
                self.floor_visual, [0, 0, z - 1e-3], [0, 0, 0, 1], physicsClientId=cid
            )
        return cid


#: the child process that tries the EGL plugin (it ends its process where EGL cannot start)
_EGL_PROBE = """
import sys, pybullet
c = pybullet.connect(pybullet.DIRECT)
if pybullet.loadPlugin(sys.argv[1], "_eglRendererPlugin", physicsClientId=c) < 0:
    sys.exit(3)
pybullet.getCameraImage(8, 8, renderer=pybullet.ER_BULLET_HARDWARE_OPENGL, physicsClientId=c)
"""


@functools.cache
def egl_works() -> bool:
    """Whether pybullet's EGL renderer plugin loads and draws here. Tried once per process, in a
    child process: where no EGL display opens, the plugin ends the process that loads it (exit
    1, "failed to EGL with glad"), so it cannot fail softly in this one."""
    loader = pkgutil.get_loader("eglRenderer")
    if loader is None:
        return False
    try:
        probe = subprocess.run(
            [sys.executable, "-c", _EGL_PROBE, loader.get_filename()],  # type: ignore[attr-defined]
            capture_output=True,
            timeout=120,
        )
    except (OSError, subprocess.TimeoutExpired):
        return False
    return probe.returncode == 0


def choose(renderer: str = "auto") -> str:
    """``egl`` or ``tiny``: ``auto`` is EGL where :func:`egl_works`, else the TinyRenderer (the
    environment variable ``CPGFLOW_RENDERER``, ``egl`` or ``tiny``, decides instead)."""
    if renderer not in RENDERERS:
        raise ValueError(f"renderer must be one of {', '.join(RENDERERS)}, got {renderer!r}")
    if renderer == "auto":
        renderer = os.environ.get("CPGFLOW_RENDERER", "auto")
    if renderer == "auto":
        renderer = "egl" if egl_works() else "tiny"
    return renderer


class Renderer:
    """Draws poses of the robot in ``world`` from a :class:`Camera`, ``size`` = (width, height)
    pixels, with the renderer :func:`choose` picks (``egl``: without trying it first; where EGL
    cannot start, the plugin ends this process); which one draws is :attr:`backend`."""

    def __init__(
        self,
        world: _worlds.World | str | Path | None,
        size: tuple[int, int] = (640, 360),
        camera: Camera | None = None,
        params: HexapodParams | None = None,
        renderer: str = "auto",
    ):
        renderer = choose(renderer)
        self.size, self.camera = (int(size[0]), int(size[1])), camera or Camera()
        self.world = _worlds.resolve(world)
        self._scene = _Scene(self.world, params or HexapodParams(), egl=renderer != "tiny")
        self.backend = "egl" if self._scene.plugin >= 0 else "tiny"
        egl = self.backend == "egl"
        self._flag = pybullet.ER_BULLET_HARDWARE_OPENGL if egl else pybullet.ER_TINY_RENDERER
        w, h = self.size
        self._projection = pybullet.computeProjectionMatrixFOV(self.camera.fov_deg, w / h, 0.02, 30.0)
        self._colour()

    @property
    def name(self) -> str:
        """The renderer drawing, as the output says it."""
        return NAMES[self.backend]

    def _colour(self) -> None:
        s, cid = self._scene, self._scene.cid

        def paint(body: int, link: int, what: str) -> None:
            pybullet.changeVisualShape(body, link, rgbaColor=_COLOURS[what], physicsClientId=cid)

        for name, link in s.link.items():
            part = name.rpartition("_")[2] if "_" in name else "body"  # rear, front: the body
            paint(s.robot, link, part if part in ("body", "foot") else "leg")
        for body in s.env.terrain_ids:
            paint(body, -1, "terrain")
        for body in s.env.predator_ids:
            paint(body, -1, "predator")

    def set_pose(self, pose: np.ndarray) -> None:
        """Put the robot (and the predators) into ``pose`` (a vector of :func:`pose_of`)."""
        s, cid = self._scene, self._scene.cid
        pose = np.asarray(pose, dtype=float)
        pybullet.resetBasePositionAndOrientation(
            s.robot, pose[BASE].tolist(), pose[ORIENTATION].tolist(), physicsClientId=cid
        )
        for j, q in zip(s.joint_index, pose[JOINTS]):
            pybullet.resetJointState(s.robot, j, float(q), physicsClientId=cid)
        rest = pose[ROBOT_SIZE:].reshape(-1, 7)
        for body, p in zip(s.env.predator_ids, rest):
            pybullet.resetBasePositionAndOrientation(
                body, p[:3].tolist(), p[3:].tolist(), physicsClientId=cid
            )

    def frame(self, pose: np.ndarray, target=None) -> np.ndarray:
        """A (height, width, 3) uint8 picture of ``pose``, the camera looking at ``target`` (x, y,
        z; default: the base)."""
        self.set_pose(pose)
        cam, (w, h) = self.camera, self.size
        target = np.asarray(pose[BASE] if target is None else target, dtype=float)
        view = pybullet.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=target.tolist(),
            distance=cam.distance,
            yaw=cam.yaw_deg,
            pitch=cam.pitch_deg,
            roll=0.0,
            upAxisIndex=2,
        )
        with quiet_c_output():  # the plugin tells of its context on the first pictures
            _, _, rgba, _, _ = pybullet.getCameraImage(
                w,
                h,
                view,
                self._projection,
                renderer=self._flag,
                flags=pybullet.ER_NO_SEGMENTATION_MASK,
                physicsClientId=self._scene.cid,
            )
        return np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3].copy()

    def close(self) -> None:
        if self._scene.cid is not None:
            with quiet_c_output():
                if self._scene.plugin >= 0:
                    pybullet.unloadPlugin(self._scene.plugin, physicsClientId=self._scene.cid)
                self._scene.close()

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def follow(base: np.ndarray, t: np.ndarray, window_s: float = 1.0) -> np.ndarray:
    """Camera targets for the base positions ``base`` (n, 3) at times ``t``: the positions
    averaged over ``window_s`` around each time, so the camera glides instead of bobbing with
    every step (a fall or a turn-over moves it within half a window)."""
    if len(t) < 2:
        return np.asarray(base, dtype=float).copy()
    dt = float(np.median(np.diff(t)))
    half = max(0, int(round(window_s / dt / 2))) if dt > 0 else 0
    c = np.cumsum(np.vstack([np.zeros((1, 3)), base]), axis=0)
    k = np.arange(len(base))
    lo, hi = np.maximum(k - half, 0), np.minimum(k + half + 1, len(base))
    return (c[hi] - c[lo]) / (hi - lo)[:, None]
