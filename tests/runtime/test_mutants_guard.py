"""More framework behaviour pinned against mutants that lived (benchmarks/mutation.py, seed 1):
the non-finite guard's report of an element of a vector port, --input archives that must not be
unpickled, the argparse error path, graph editing and block registration. Expected values are
hand-computed: the element that overflows, the messages as the CLI documents them."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from cpgflow.runtime import Graph, GraphError, NonFiniteError
from cpgflow.runtime.cli import main
from cpgflow.runtime.fileformat import InputSpec


def _overflow_graph() -> Graph:
    """u (2 x 3) -> Gain k = 10 -> UnitDelay: an input of 1e308 overflows to inf in g.y."""
    g = Graph()
    g.inputs["u"] = InputSpec(dtype="float64", shape=[2, 3])
    g.add("g", "Gain", {"shape": [2, 3], "k": 10.0}, inputs={"u": "inputs.u"})
    g.add("d", "UnitDelay", {"shape": [2, 3]}, inputs={"u": "g.y"})
    return g


@pytest.mark.parametrize("batch", [1, 2])
def test_an_overflow_in_one_element_of_a_vector_output_is_named_by_its_index(batch):
    u = np.zeros((5, batch, 2, 3))
    u[3:, batch - 1, 0, 2] = 1e308  # finite input; 10 x 1e308 = inf from tick 3 on
    with pytest.raises(NonFiniteError) as err, warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # numpy's overflow warning
        _overflow_graph().build(batch=batch).run(5, inputs={"u": u if batch > 1 else u[:, 0]})
    e = err.value
    assert (e.block, e.port, e.tick, e.instance, e.hit.index) == ("g", "y", 3, batch - 1, (0, 2))
    assert e.message.startswith(
        f"non-finite value: block 'g' (Gain) output 'y'[0, 2] is inf at tick 3, instance {batch - 1}: "
    )


# ----- --input archives ---------------------------------------------------------------------------
def _input_error(tmp_path, capsys, path) -> str:
    from conftest import GRAPHS

    pair = str(GRAPHS / "valid" / "sum_pair.yaml")
    assert main(["run", pair, "-q", "--ticks", "3", "--input", str(path)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return err.splitlines()[0]


def test_an_input_archive_of_python_objects_is_never_unpickled(tmp_path, capsys):
    p = tmp_path / "in.npz"
    np.savez(p, a=np.array([1, "x", None], dtype=object))
    assert _input_error(tmp_path, capsys, p) == (
        f"{p}: key 'a': cannot read its array: Object arrays cannot be loaded when allow_pickle=False"
    )


def test_an_input_that_is_a_folder_is_a_command_line_error(tmp_path, capsys):
    assert (
        _input_error(tmp_path, capsys, tmp_path) == f"command line: --input {tmp_path}: is not a regular file"
    )


# ----- argparse's own errors ------------------------------------------------------------------------
def test_an_invalid_choice_is_one_line_naming_the_option(capsys):
    assert main(["run", "--nonfinite", "x"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err == [
        "command line: --nonfinite: invalid choice: 'x' (choose from 'raise', 'warn', 'ignore')",
        "(`cpgflow run --help` lists the options)",
    ]


# ----- blocks listing -------------------------------------------------------------------------------
def test_a_type_whose_ports_need_parameters_says_so(capsys):
    assert main(["blocks", "CurrentError"]) == 0
    assert capsys.readouterr().out.splitlines()[1] == "  (ports depend on required parameters)"


def test_blocks_json_gives_an_input_port_s_default_and_range(capsys):
    import json

    assert main(["blocks", "--json", "ChaosCPG"]) == 0
    (p,) = json.loads(capsys.readouterr().out)[0]["inputs"]
    assert (p["name"], p["type"], p["default"], p["range"]) == ("p", "int64", 0, [0, 1000])


# ----- graph editing --------------------------------------------------------------------------------
def test_a_graph_input_can_be_wired_by_connect():
    g = Graph()
    g.inputs["a"] = InputSpec(dtype="float64")
    g.add("k", "Gain", {"k": 3.0})
    g.connect("inputs.a", "k.u")
    g.probe("k.y")
    assert g.build().run(2, inputs={"a": np.array([1.0, 2.0])})["k.y"][:, 0].tolist() == [3.0, 6.0]


def test_bad_graph_input_and_output_specs_are_named_as_such():
    with pytest.raises(GraphError) as err:
        Graph().add_input("x", dtype="complex")
    assert err.value.message == "graph input 'x': Input should be 'float64', 'int64' or 'bool'"
    with pytest.raises(GraphError) as err:
        Graph().add_output("bad name", "a.y")
    assert err.value.message == "graph output name 'bad name' must be an identifier (letters, digits, '_')"


# ----- registration ---------------------------------------------------------------------------------
def test_a_second_block_type_of_the_same_name_is_refused_and_the_same_class_again_is_not(monkeypatch):
    from cpgflow.blocks.arithmetic import Gain
    from cpgflow.runtime import registry

    monkeypatch.setattr(registry, "_REGISTRY", dict(registry._REGISTRY))
    assert registry.register(Gain) is Gain  # the same class again: a no-op

    class Gain2(Gain):
        pass

    Gain2.__name__ = "Gain"
    with pytest.raises(TypeError, match="block type 'Gain' is registered twice"):
        registry.register(Gain2)
    assert registry._REGISTRY["Gain"] is Gain


# ----- output errors name their file ----------------------------------------------------------------
def test_an_output_error_names_the_file_and_keeps_the_errno(tmp_path):
    from cpgflow.runtime.files import output_error

    exc = output_error(tmp_path / "r.npz", OSError(28, "No space left on device"))
    assert (exc.filename, exc.errno) == (str(tmp_path / "r.npz"), 28)
    assert exc.message == f"cannot write '{tmp_path / 'r.npz'}': No space left on device"
