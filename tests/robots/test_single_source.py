"""One source of truth for every robot and paper number: each of these is defined once, and a test
here fails when two places that must agree do not.

- the sensor channels (robots/channels.py ``CHANNELS``): the robot block's outputs, the sensor
  interface's inputs and outputs, what the controllers read;
- the joints (robots/model.py ``JOINT_NAMES``, ``JOINT_WINDOWS``): the controller's command order,
  the actuator block's windows, the robot's targets;
- the rates: the closed-loop graphs give no ``dt``, the runtime derives it from the robot;
- parameters: no shipped graph file restates a value its block (or its subgraph) already has.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from cpgflow.blocks import motor
from cpgflow.robots.actuators import AMOSWD06Joints
from cpgflow.robots.block import AMOSWD06
from cpgflow.robots.channels import CHANNEL_NAMES, CHANNELS
from cpgflow.robots.model import JOINT_NAMES, window_arrays
from cpgflow.runtime import Graph
from cpgflow.runtime.plugins import graph_dirs
from cpgflow.runtime.registry import resolve

GRAPHS = graph_dirs()[0]
GRAPH_FILES = sorted(GRAPHS.glob("*.yaml"))
CONTROLLERS = ("amos_wd06.yaml", "amos_wd06_learning.yaml", "amos_wd06_learning_escape.yaml")
CLOSED_LOOPS = (
    "amos_wd06_closed_loop.yaml",
    "amos_wd06_learning_closed_loop.yaml",
    "amos_wd06_learning_escape_closed_loop.yaml",
)


def raw(path: Path) -> dict[str, Any]:
    """A graph file as written (no ``extends`` merged, no defaults filled in)."""
    return yaml.safe_load(path.read_text()) or {}


# ---- sensor channels ---------------------------------------------------------------------------


def test_the_robot_outputs_the_channels_and_its_ground_truth():
    names = [p.name for p in AMOSWD06.outputs]
    assert tuple(names[: len(CHANNEL_NAMES)]) == CHANNEL_NAMES
    for port in AMOSWD06.outputs[len(CHANNEL_NAMES) :]:  # pose, feet: for plots, not for a controller
        assert port.doc.startswith("ground truth, not a sensor"), port.name


def test_the_sensor_interface_takes_and_gives_every_channel_by_name():
    g = Graph.load(GRAPHS / "sensor_interface.yaml")
    assert set(g.inputs) == set(g.outputs) == set(CHANNEL_NAMES)
    for c in CHANNELS:  # what the file declares of a channel is what the robot delivers
        spec = g.inputs[c.name]
        assert tuple(spec.shape or ()) == c.shape, c.name
        assert spec.unit in (None, c.unit), c.name


@pytest.mark.parametrize("name", CONTROLLERS)
def test_a_controller_reads_only_what_the_sensor_interface_gives(name):
    assert set(Graph.load(GRAPHS / name).inputs) <= set(Graph.load(GRAPHS / "sensor_interface.yaml").outputs)


# ---- joints ------------------------------------------------------------------------------------


def test_the_controllers_command_order_is_the_robots_joint_order():
    assert [n.replace(".", "_") for n in motor.JOINT_NAMES] == list(JOINT_NAMES[:-1])
    assert JOINT_NAMES[-1] == "BJ"
    flat = Graph.load(GRAPHS / "amos_wd06.yaml").validate()
    (m,) = AMOSWD06Joints.inputs
    (targets,) = AMOSWD06.inputs
    assert flat.port_of(flat.outputs["m"]).shape == m.shape
    assert AMOSWD06Joints.outputs[0].shape == targets.shape == (len(JOINT_NAMES),)


def _targets(commands: float) -> np.ndarray:
    g = Graph.load(GRAPHS / "actuator_interface.yaml")
    g.probe("joints.targets")
    return g.build().run(1, inputs={"m": np.full((1, 18), commands)})["joints.targets"][0, 0]


def test_the_actuator_block_maps_onto_the_robot_models_windows():
    block = AMOSWD06Joints()
    lo, hi = window_arrays()
    np.testing.assert_allclose(block.output(-np.ones(18)), [*lo, 0.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(block.output(np.ones(18)), [*hi, 0.0], rtol=0, atol=1e-15)


def test_the_shipped_actuator_interface_runs_the_robot_models_windows():
    lo, hi = window_arrays()
    np.testing.assert_allclose(_targets(-1.0), [*lo, 0.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(_targets(1.0), [*hi, 0.0], rtol=0, atol=1e-15)


def test_the_actuator_interface_needs_no_physics():
    code = (
        "import sys; from cpgflow.runtime import Graph; "
        "g = Graph(); g.add_subgraph('controller', 'amos_wd06.yaml'); "
        "g.add_subgraph('actuators', 'actuator_interface.yaml', inputs={'m': 'controller.m'}); "
        "g.probe('actuators.targets'); g.build().run(3); "
        "assert 'pybullet' not in sys.modules, 'pybullet imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


# ---- rates -------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", CLOSED_LOOPS)
def test_a_closed_loop_gives_no_dt(name):
    assert "dt" not in raw(GRAPHS / name)


@pytest.mark.parametrize("name", CLOSED_LOOPS)
def test_the_derived_dt_is_the_robots_control_step(name):
    g = Graph.load(GRAPHS / name)
    robot = g.find_block("robot")
    assert g.validate().dt == robot.block_class()(**robot.params).tick_seconds()


# ---- parameters --------------------------------------------------------------------------------


def _plain(value: Any) -> Any:
    if isinstance(value, BaseModel):
        return _plain(value.model_dump())
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _validated(cls, params: dict[str, Any], name: str) -> Any:
    return _plain(getattr(cls(**params).params, name))


def _value_in(graph: Graph, path: str) -> Any:
    """What ``member.param`` (``sub.member.param``, ...) is inside ``graph`` without an override."""
    head, _, rest = path.partition(".")
    node = graph.nodes[head]
    if node.is_subgraph:
        if rest in node.params:
            return _plain(node.params[rest])
        return _value_in(node.graph, rest)
    cls = node.block_class()
    return _validated(cls, node.params, rest)


def _leaf(graph: Graph, path: str):
    """The block class and explicit params of the leaf block that ``path`` (``a.b.param``) sets."""
    head, _, rest = path.partition(".")
    node = graph.nodes[head]
    return _leaf(node.graph, rest) if node.is_subgraph else (node.block_class(), node.params, rest)


def restated(path: Path) -> list[str]:
    """The parameters ``path`` gives that equal what its block or subgraph has without them."""
    found = []
    for name, entry in (raw(path).get("blocks") or {}).items():
        given = entry.get("params") or {}
        if "type" in entry:
            cls = resolve(entry["type"])
            for param in given:
                default = cls.Params.model_fields[param].get_default(call_default_factory=True)
                if default is not PydanticUndefined and _validated(cls, given, param) == _plain(default):
                    found.append(f"{name}.{param}")
        else:
            sub = Graph.load(path.parent / entry["graph"])
            for target, value in given.items():
                cls, params, param = _leaf(sub, target)
                if _validated(cls, {**params, param: value}, param) == _value_in(sub, target):
                    found.append(f"{name}.{target}")
    return found


#: graph files of other rooms that still restate their blocks' defaults (their owners have the
#: list): strict, so a file cleaned of them fails here until its entry is deleted
NOT_YET_CLEAN: set[str] = set()
NOT_YET = pytest.mark.xfail(
    strict=True, reason="restates block defaults; delete it from NOT_YET_CLEAN once clean"
)


@pytest.mark.parametrize(
    "path",
    [pytest.param(p, id=p.name, marks=[NOT_YET] if p.name in NOT_YET_CLEAN else []) for p in GRAPH_FILES],
)
def test_no_graph_file_restates_a_default(path):
    assert restated(path) == [], "equal to the block's (or subgraph's) own value: delete, keep the comment"
