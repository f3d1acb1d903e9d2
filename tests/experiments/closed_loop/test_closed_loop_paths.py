"""Every path the experiments read and set in a closed-loop graph is resolved when the graph is
loaded: a renamed block fails there, naming the path, the file and the line, before any physics."""

import re
import shutil
from pathlib import Path

import pytest

from cpgflow.experiments import learning
from cpgflow.experiments.closed_loop import paths as P
from cpgflow.experiments.closed_loop.graph import GRAPH, closed_loop_graph
from cpgflow.runtime import Graph, GraphError

SHIPPED = Path(Graph.load(GRAPH).source).parent


def located(message: str, file: Path) -> bool:
    """``message`` starts with ``file:line:column:``."""
    return re.match(rf"{re.escape(str(file))}:\d+:\d+: ", message) is not None


def test_every_shipped_closed_loop_graph_holds_the_paths_its_experiments_use():
    closed_loop_graph()
    for task in learning.TASKS.values():
        learning.learning_graph(task)


def test_a_renamed_robot_block_fails_at_load_naming_each_path_and_the_line(tmp_path):
    variant = tmp_path / "renamed_robot.yaml"
    variant.write_text(re.sub(r"\brobot\b", "hexapod", (SHIPPED / GRAPH).read_text()))
    with pytest.raises(GraphError) as err:
        closed_loop_graph(path=variant)
    lines = str(err.value).splitlines()
    for path in (P.POSE, P.FEET, *P.FC, P.WORLD, P.SEED):
        line = next((x for x in lines if f"'{path}'" in x), None)
        assert line is not None, (path, lines)
        assert located(line, variant) and "has no block 'robot'" in line, line
        assert line.split(": ", 1)[1].startswith(f"{P.ROBOT.purpose} reads"), (
            line
        )  # where the path is written


def test_a_renamed_block_deep_in_the_controller_fails_at_the_subgraph_that_lost_it(tmp_path):
    """The gait selector renamed in a copy of gait_selection.yaml, included through copies of
    the closed loop and the controller: the forced period and the selector's periods are named,
    with the line that includes the renamed file and the closest name."""
    for name in (GRAPH, "amos_wd06.yaml"):
        shutil.copy(SHIPPED / name, tmp_path / name)
    text = (SHIPPED / "gait_selection.yaml").read_text()
    (tmp_path / "gait_selection.yaml").write_text(re.sub(r"\bselector\b", "period_selector", text))
    with pytest.raises(GraphError) as err:
        closed_loop_graph(path=tmp_path / GRAPH, period=4)
    lines = str(err.value).splitlines()
    assert len(lines) == len(P.SELECTOR.params), lines  # only the selector's paths broke
    for path, line in zip(P.SELECTOR.params, lines):
        assert f"'{path}'" in line and "did you mean 'period_selector'" in line, line
        assert located(line, tmp_path / "amos_wd06.yaml"), line  # graph: gait_selection.yaml


def test_a_learning_path_missing_from_the_base_closed_loop_is_named():
    """The base closed loop has no learning neuron: asked for the learning paths it says so."""
    with pytest.raises(GraphError, match=re.escape(f"'{P.WEIGHTS}'")):
        closed_loop_graph(paths=learning.SLOPE.paths)
