"""The command line's outputs and error lines, in-process, exactly as a user sees them: what
``cpgflow blocks`` prints, the options that do not apply, the faults of an ``--input`` archive.
Written against mutants the rest of the fast suite let live (benchmarks/mutation.py); each
expected line is the documented format, written out by hand."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import GRAPHS

from cpgflow.runtime.cli import main

PAIR = str(GRAPHS / "valid" / "sum_pair.yaml")  # inputs a, b without defaults


def lines(capsys) -> tuple[list[str], list[str]]:
    out, err = capsys.readouterr()
    assert "Traceback" not in err, err
    return out.splitlines(), err.splitlines()


# ----- cpgflow blocks ----------------------------------------------------------------------------
def test_blocks_prints_ports_params_feedthrough_and_module_of_a_type(capsys):
    assert main(["blocks", "Sum"]) == 0
    out, _ = lines(capsys)
    assert out == [
        "Sum: y = Σ w_i·in_i over n inputs in0 … in{n-1} (weights default to 1).",
        "  inputs   in0: float64, in1: float64",
        "  outputs  y: float64",
        "  params   shape: list = [], n: int = 2, weights: list[float] | None = None",
        "  feedthrough in0, in1",
        "  from     cpgflow.blocks.arithmetic",
    ]


def test_blocks_prints_states_and_a_literal_type_without_the_typing_prefix(capsys):
    assert main(["blocks", "HysteresisNeuron", "Constant"]) == 0
    out, _ = lines(capsys)
    assert "  states   y: float64" in out
    assert "  inputs   -" in out  # Constant has none
    dtype = "dtype: Literal['float64', 'int64', 'bool'] = 'float64'"
    assert f"  params   shape: list = [], value: float = 0.0, {dtype}" in out


def test_blocks_json_names_the_module_and_the_defaults(capsys):
    assert main(["blocks", "--json", "Gain"]) == 0
    (row,) = json.loads(capsys.readouterr().out)
    assert row["module"] == "cpgflow.blocks.arithmetic"
    assert row["params"]["k"] == {"type": "float", "default": 1.0, "doc": "gain"}
    assert row["feedthrough"] == ["u"]


# ----- options that do not apply -------------------------------------------------------------------
MAIN_ONLY = "applies to the main job (cpgflow run without a graph), not to a graph; a graph runs --ticks"
GRAPH_ONLY = (
    "applies to a graph run (cpgflow run GRAPH), not to the main job (cpgflow run without a graph), "
    "which records into its run folder (--out)"
)


@pytest.mark.parametrize(
    "argv, shown, what",
    [
        ([PAIR, "--seconds", "5"], "--seconds 5", MAIN_ONLY),
        ([PAIR, "--gui"], "--gui", MAIN_ONLY),  # a flag is named alone
        (["--batch", "2"], "--batch 2", GRAPH_ONLY),
        (["--probe", "a.b", "--probe", "c.d"], "--probe a.b c.d", GRAPH_ONLY),
    ],
)
def test_an_option_that_does_not_apply_is_a_command_line_error(argv, shown, what, capsys):
    assert main(["run", *argv]) == 2
    _, err = lines(capsys)
    assert err[0] == f"command line: {shown}: {what}"


def test_draw_names_the_formats_a_wrong_suffix_could_have_been(tmp_path, capsys):
    out = tmp_path / "x.txt"
    assert main(["draw", PAIR, "--output", str(out)]) == 2
    _, err = lines(capsys)
    assert (
        err[0] == f"command line: --output {out}: the suffix picks the format, one of "
        ".svg, .png, .dot, .mmd, .html"
    )
    assert not out.exists()


# ----- --input archives ----------------------------------------------------------------------------
def _input_error(path, capsys) -> str:
    assert main(["run", PAIR, "-q", "--ticks", "3", "--input", str(path)]) == 2
    _, err = lines(capsys)
    return err[0]


def test_an_empty_input_file_is_named_as_empty(tmp_path, capsys):
    p = tmp_path / "in.npz"
    p.write_bytes(b"")
    assert _input_error(p, capsys) == f"{p}: not an .npz archive of arrays (np.savez): the file is empty"


def test_a_single_npy_array_as_input_says_what_to_give_instead(tmp_path, capsys):
    p = tmp_path / "in.npy"
    np.save(p, np.zeros(3))
    assert _input_error(p, capsys) == (
        f"{p}: a single .npy array; --input takes an .npz archive with one array per graph input "
        "(np.savez(path, NAME=array)); the graph's inputs: a, b"
    )


def test_a_mistyped_input_key_gets_the_one_close_name(tmp_path, capsys):
    p = tmp_path / "in.npz"
    np.savez(p, aa=np.zeros(3))
    assert (
        _input_error(p, capsys)
        == f"{p}: key 'aa' is no input of the graph — did you mean 'a'? (its inputs: a, b)"
    )


def test_a_non_finite_input_sample_is_named_with_its_index(tmp_path, capsys):
    p = tmp_path / "in.npz"
    np.savez(p, a=np.zeros(3), b=np.array([0.0, 1.0, -np.inf]))
    assert _input_error(p, capsys) == f"{p}: key 'b': non-finite value -inf at index (2,)"


def test_a_zip_member_that_is_no_array_is_named(tmp_path, capsys):
    import zipfile

    p = tmp_path / "in.npz"
    with zipfile.ZipFile(p, "w") as z:
        z.writestr("a.npy", b"\x93NUMPY\x01\x00garbage")
    assert _input_error(p, capsys).startswith(f"{p}: key 'a': cannot read its array: ")


# ----- the run command's own lines ---------------------------------------------------------------
def test_a_graph_input_without_default_and_without_input_says_what_to_give(capsys):
    assert main(["run", PAIR, "-q", "--ticks", "3"]) == 2
    _, err = lines(capsys)
    assert (
        err[0]
        == "command line: graph input 'a' (float64) has no default: give --input FILE.npz with an array 'a'"
    )


def test_a_float_option_that_is_no_number_says_so(capsys):
    assert main(["run", PAIR, "--ticks", "3", "--input", "x.npz", "--seconds", "abc"]) == 2
    _, err = lines(capsys)
    assert err[0] == "command line: --seconds abc: expected a number"


def test_run_without_a_graph_and_without_a_main_job_says_which_entry_point_is_missing(monkeypatch, capsys):
    monkeypatch.setattr("cpgflow.runtime.commands.main_job", lambda: None)
    assert main(["run"]) == 2
    _, err = lines(capsys)
    assert err[0] == (
        "command line: no graph given, and no main job is installed (entry point group 'cpgflow.main')"
    )


def test_run_help_says_what_runs_without_a_graph_and_groups_its_options(capsys):
    assert main(["run", "--help"]) == 0
    out = capsys.readouterr().out
    assert "graph file; without one: the closed-loop AMOS-WD06" in " ".join(out.split())
    assert "\nwithout a graph (main job):\n" in out


@pytest.mark.parametrize(
    "filename, expected",
    [(None, "No space left on device"), ("out/r.npz", "out/r.npz: No space left on device")],
)
def test_an_os_error_is_one_line_naming_the_file_when_it_has_one(filename, expected, monkeypatch, capsys):
    import errno

    def full_disk():
        raise OSError(errno.ENOSPC, "No space left on device", filename)

    monkeypatch.setattr("cpgflow.runtime.fileformat.json_schema", full_disk)
    assert main(["schema"]) == 2
    assert capsys.readouterr().err == expected + "\n"


@pytest.mark.parametrize("shape", [(3, 4, 5), (2,)], ids=["wrong shape", "too short"])
def test_an_input_array_of_the_wrong_shape_is_reported_in_the_input_file(shape, tmp_path, capsys):
    p = tmp_path / "in.npz"
    np.savez(p, a=np.zeros(shape), b=np.zeros(3))
    assert _input_error(p, capsys) == f"{p}: graph input 'a': expected shape (3, 1) or (3,), got {shape}"


# ----- a graph run's defaults and its recording's name ----------------------------------------------
LOOP = str(GRAPHS / "valid" / "loop.yaml")


def test_a_graph_run_without_ticks_runs_1000_and_a_record_name_gets_npz_appended(tmp_path, capsys):
    assert main(["run", LOOP, "-q", "--record", str(tmp_path / "r.data")]) == 0
    out, _ = lines(capsys)
    assert out[0].startswith("ran 1000 ticks x 1 instance(s) of 'loop' in ")
    assert out[1] == f"recorded neuron.y, sum.y -> {tmp_path / 'r.data.npz'}"
    from cpgflow.runtime import Recording

    assert Recording.load(tmp_path / "r.data.npz").ticks == 1000


def test_a_record_path_in_a_missing_folder_is_a_command_line_error(tmp_path, capsys):
    target = tmp_path / "nodir" / "x.npz"
    assert main(["run", LOOP, "-q", "--record", str(target)]) == 2
    _, err = lines(capsys)
    assert err[0] == f"command line: --record {target}: no folder '{tmp_path / 'nodir'}'"


def test_a_bad_allow_import_module_name_is_a_command_line_error(capsys):
    assert main(["validate", LOOP, "--allow-import", "bad name"]) == 2
    _, err = lines(capsys)
    assert err[0] == (
        "command line: --allow-import bad name: cannot allow imports of 'bad name': "
        "expected a module name such as 'mylab.blocks'"
    )
