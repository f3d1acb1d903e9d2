"""Replay's checks of what it is given to play: each fault of ``data`` or of a recording file, with
its exact message, located at the parameter at fault (``data``, ``file`` or ``key``), and the
samples it accepts (numbers of one shape, as floats)."""

from __future__ import annotations

import numpy as np
import pytest

from cpgflow.runtime import Graph
from cpgflow.runtime.cli import main

# each parameter on its own line: line 6 is `data` or `file`, line 7 is `key` (column 12 / 13)
FILE_GRAPH = "name: r\nblocks:\n  src:\n    type: Replay\n    params:\n      file: {file}\n      key: {key}\n"
DATA_GRAPH = "name: r\nblocks:\n  src:\n    type: Replay\n    params:\n      data: {data}\n"


def validate(tmp_path, monkeypatch, capsys, text: str) -> str:
    (tmp_path / "g.yaml").write_text(text + "outputs: {y: src.y}\n")
    monkeypatch.chdir(tmp_path)
    assert main(["validate", "g.yaml"]) == 2
    return capsys.readouterr().err.splitlines()[0]


@pytest.mark.parametrize(
    "file, key, where, message",
    [
        ("none.npz", "a.y", "6:13", "Replay: cannot read 'none.npz': No such file or directory"),
        (
            "text.npz",
            "a.y",
            "6:13",
            "Replay: 'text.npz' is not a .npz recording (a zip archive of .npy arrays)",
        ),
        ("empty.npz", "a.y", "7:12", "Replay: 'empty.npz' has no array 'a.y' (it has none)"),
        (
            "rec.npz",
            "flat",
            "7:12",
            "Replay: array 'flat' of 'rec.npz' has shape [3]; a recording array needs shape (T, batch, ...)",
        ),
        (
            "rec.npz",
            "nan",
            "7:12",
            "Replay array 'nan' of 'rec.npz': sample 1 is .nan (samples must be finite)",
        ),
        (
            "rec.npz",
            "inf",
            "7:12",
            "Replay array 'inf' of 'rec.npz': sample 2 is -.inf (samples must be finite)",
        ),
        ("rec.npz", "zero", "6:13", "Replay: data needs at least one sample along its first axis"),
        (
            "rec.npz",
            "obj",
            "6:13",
            "Replay: array 'obj' of 'rec.npz' cannot be read "
            "(Object arrays cannot be loaded when allow_pickle=False)",
        ),
        (
            "rec.npz",
            "deep",
            "7:12",
            "Replay: array 'deep' of 'rec.npz': a sample of shape has 17 axes; the limit is 16 "
            "(MAX_DIMS in cpgflow.runtime.block)",
        ),
    ],
)
def test_a_recording_at_fault_is_reported_at_the_parameter_that_names_it(
    file, key, where, message, tmp_path, monkeypatch, capsys
):
    (tmp_path / "text.npz").write_text("not a zip\n")
    np.savez(tmp_path / "empty.npz")
    inf = np.zeros((4, 1, 2))
    inf[2, 0, 1] = -np.inf
    np.savez(
        tmp_path / "rec.npz",
        flat=np.zeros(3),
        nan=np.array([[1.0], [np.nan], [np.nan]]),
        inf=inf,
        zero=np.zeros((0, 1)),
        deep=np.zeros((1, 1) + (1,) * 17),
        obj=np.array([[1.0], [None]], dtype=object),  # a pickle: never unpickled from a file one was sent
    )
    line = validate(tmp_path, monkeypatch, capsys, FILE_GRAPH.format(file=file, key=key))
    assert line == f"g.yaml:{where}: block 'src': {message}"


@pytest.mark.parametrize(
    "data, message",
    [
        ("[1, 'x', {a: 1}]", "Replay parameter 'data': sample 1 is 'x', not a number or a list of numbers"),
        (
            "[[1, 2], [3, 4], [5]]",
            "Replay parameter 'data': ragged: sample 2 has shape (1,), sample 0 has (2,) "
            "(every sample needs the same shape)",
        ),
        (
            "[1, [2, 3]]",
            "Replay parameter 'data': ragged: sample 1 has shape (2,), sample 0 has () "
            "(every sample needs the same shape)",
        ),
        ("[true, false]", "Replay parameter 'data': samples must be numbers, got bools (first: true)"),
        ("['a', 'b']", "Replay parameter 'data': samples must be numbers, got strings (first: 'a')"),
        ("[1.0, 2.0, .inf]", "Replay parameter 'data': sample 2 is .inf (samples must be finite)"),
        (
            "[[1, 2], [3, .nan], [.nan, 0]]",
            "Replay parameter 'data': sample 1 is .nan (samples must be finite)",
        ),
        ("[]", "Replay: data needs at least one sample along its first axis"),
    ],
)
def test_data_at_fault_is_one_message_at_the_data_line(data, message, tmp_path, monkeypatch, capsys):
    line = validate(tmp_path, monkeypatch, capsys, DATA_GRAPH.format(data=data))
    assert line == f"g.yaml:6:13: block 'src': {message}"


def test_integer_data_replays_as_floats_of_its_sample_shape(mode):
    g = Graph()
    g.add("src", "Replay", {"data": [[1, 2], [3, 4]]})
    g.probe("src.y")
    batch = 1 if mode == "single" else 2
    y = g.build(batch=batch, mode=mode).run(3, inputs={})["src.y"]
    assert y.dtype == np.float64 and y.shape == (3, batch, 2)
    assert y.tolist() == [[[1.0, 2.0]] * batch, [[3.0, 4.0]] * batch, [[3.0, 4.0]] * batch]


def test_an_integer_recording_replays_as_floats_sample_by_sample(tmp_path, mode):
    np.savez(tmp_path / "r.npz", **{"a.y": np.array([[[1, 2]], [[3, 4]], [[5, 6]]], dtype=np.int32)})
    g = Graph()
    g.add("src", "Replay", {"file": str(tmp_path / "r.npz"), "key": "a.y", "after_end": "cycle"})
    g.probe("src.y")
    batch = 1 if mode == "single" else 2
    y = g.build(batch=batch, mode=mode).run(4, inputs={})["src.y"]
    assert y.dtype == np.float64 and y.shape == (4, batch, 2)
    assert y[:, 0].tolist() == [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0], [1.0, 2.0]]
