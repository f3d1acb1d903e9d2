"""Framework behaviour the rest of the fast suite left unpinned (mutants of
benchmarks/mutation.py lived): a recording's prefix on disk, graph editing, the check of a vector
default, the memory limit's source. Expected values are hand-computed or read from the OS."""

from __future__ import annotations

import os
import textwrap
from pathlib import Path

import numpy as np
import pytest

from cpgflow.runtime import Graph, GraphError, Recording, RecordingWriter
from cpgflow.runtime.cli import main


def _ticks(t0: int, n: int) -> Recording:
    t = np.arange(t0, t0 + n)
    return Recording(t, {"a.y": t.astype(float)[:, None]})


# ----- recordings written while a run goes ------------------------------------------------------
def test_the_first_chunk_is_on_disk_at_once_and_later_ones_wait_for_the_interval(tmp_path):
    path = tmp_path / "r.npz"
    w = RecordingWriter(path, flush_seconds=3600.0)
    w.write(_ticks(0, 5))  # the first chunk: written at once, a killed run keeps it
    w.write(_ticks(5, 5))  # within the interval: buffered
    assert len(list(w.folder.glob("chunk-*.npz"))) == 1
    prefix = Recording.load(path)  # no file yet: the chunks' prefix
    assert not prefix.complete and prefix.t.tolist() == [0, 1, 2, 3, 4]
    w.close()
    full = Recording.load(path)
    assert full.complete and full["a.y"][:, 0].tolist() == list(range(10))
    assert not w.folder.exists()


def test_a_gap_in_the_chunks_ends_the_prefix_there(tmp_path):
    path = tmp_path / "r.npz"
    w = RecordingWriter(path, flush_seconds=0.0)  # every write is a chunk
    for t0 in (0, 4, 8):
        w.write(_ticks(t0, 4))
    chunks = sorted(w.folder.iterdir())
    assert len(chunks) == 3
    chunks[1].unlink()  # ticks 4..7 lost: 8..11 do not follow 0..3
    rec = Recording.load(path)
    assert not rec.complete and rec.t.tolist() == [0, 1, 2, 3]
    assert rec["a.y"][:, 0].tolist() == [0.0, 1.0, 2.0, 3.0]


# ----- graph editing ----------------------------------------------------------------------------
def _pair() -> Graph:
    g = Graph()
    g.add("a", "Constant", {"value": 1.0})
    g.add("b", "Gain", {"k": 2.0}, inputs={"u": "a.y"})
    g.add("c", "Constant", {"value": 3.0})
    g.outputs.update({"ya": "a.y", "yb": "b.y", "yc": "c.y"})
    return g


def test_removing_a_block_drops_the_outputs_that_name_it_and_keeps_the_others():
    g = _pair().remove("a")
    assert g.outputs == {"yb": "b.y", "yc": "c.y"}
    assert "u" not in g.nodes["b"].inputs


def test_disconnecting_an_unconnected_port_names_it():
    g = _pair()
    with pytest.raises(GraphError) as err:
        g.disconnect("c.u")
    assert err.value.message == "c.u is not connected"
    g.disconnect("b.u")
    assert g.nodes["b"].inputs == {}


def test_a_graph_input_with_a_bad_name_is_named_as_a_graph_input():
    with pytest.raises(GraphError, match="graph input"):
        Graph().add_input("not a name")


# ----- input defaults ---------------------------------------------------------------------------
@pytest.mark.parametrize("default", ["[.nan, 1.0]", "[1.0, .inf]", "[[1.0], [.nan]]"])
def test_a_non_finite_element_anywhere_in_a_vector_default_is_refused(default, tmp_path, capsys):
    shape = "[2, 1]" if default.startswith("[[") else "[2]"
    f = tmp_path / "g.yaml"
    f.write_text(
        textwrap.dedent(f"""\
        name: t
        inputs:
          v: {{dtype: float64, shape: {shape}, default: {default}}}
        blocks:
          g: {{type: Gain, params: {{shape: {shape}}}, inputs: {{u: inputs.v}}}}
        outputs: {{y: g.y}}
        """)
    )
    assert main(["validate", str(f)]) == 2
    err = capsys.readouterr().err.splitlines()[0]
    assert err.startswith(f"{f}:3:") and err.endswith("must be finite"), err


# ----- the memory limit -------------------------------------------------------------------------
def test_the_memory_limit_is_half_the_physical_memory_the_os_reports():
    from cpgflow.runtime import simulator

    with open("/proc/meminfo", encoding="ascii") as f:
        total_kib = int(next(line for line in f if line.startswith("MemTotal:")).split()[1])
    assert abs(simulator._physical_memory() - total_kib * 1024) <= os.sysconf("SC_PAGE_SIZE")


def test_without_the_os_figure_the_memory_limit_assumes_8_gib(monkeypatch):
    from cpgflow.runtime import simulator

    def no_sysconf(name):
        raise ValueError(name)

    monkeypatch.setattr(simulator.os, "sysconf", no_sysconf)
    assert simulator._physical_memory() == 8 * 2**30


# ----- subgraphs added in code are saved as references to their files ------------------------------
def test_a_subgraph_added_by_path_or_as_a_loaded_graph_is_saved_as_its_file(tmp_path):
    from conftest import GRAPHS

    pair = GRAPHS / "valid" / "sum_pair.yaml"
    g = Graph()
    g.add("one", "Constant", {"value": 1.0})
    g.add_subgraph("by_path", str(pair), inputs={"a": "one.y", "b": "one.y"})
    g.add_subgraph("loaded", Graph.load(pair), inputs={"a": "by_path.y", "b": "one.y"})
    g.outputs["y"] = "loaded.y"
    g.save(tmp_path / "top.yaml")
    saved = Graph.load(tmp_path / "top.yaml")
    assert saved.nodes["by_path"].graph_file == str(pair)
    assert saved.nodes["loaded"].graph_file == str(pair)
    saved.probe("loaded.y")
    assert saved.build().run(2)["loaded.y"][:, 0].tolist() == [3.0, 3.0]  # (1 + 1) + 1


# ----- --allow-import takes several modules -------------------------------------------------------
def test_allow_import_is_repeatable_and_each_module_is_importable(tmp_path, monkeypatch, capsys):
    for mod, k in (("mut_lib_a", 2.0), ("mut_lib_b", 3.0)):
        (tmp_path / f"{mod}.py").write_text(
            "from cpgflow.blocks.arithmetic import Gain\n\n\n"
            f"class Times(Gain):\n    def output(self, u):\n        return {k} * u\n"
        )
    (tmp_path / "g.yaml").write_text(
        "blocks:\n  c: {type: Constant, params: {value: 1.0}}\n"
        "  a: {type: 'mut_lib_a:Times', inputs: {u: c.y}}\n"
        "  b: {type: 'mut_lib_b:Times', inputs: {u: a.y}}\n"
        "outputs: {y: b.y}\n"
    )
    monkeypatch.setenv("PYTHONPATH", str(tmp_path))
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr("cpgflow.runtime.registry._ALLOWED", set())  # trust lasts for the process
    g = str(tmp_path / "g.yaml")
    assert main(["validate", g, "--allow-import", "mut_lib_a", "--allow-import", "mut_lib_b"]) == 0
    assert capsys.readouterr().out.startswith(f"{g}: ok (3 blocks")


# ----- paths into a graph -----------------------------------------------------------------------
def test_a_path_to_a_missing_block_with_no_close_name_lists_the_blocks_at_the_blocks_line():
    from conftest import GRAPHS

    from cpgflow.runtime import check_paths

    loop = GRAPHS / "valid" / "loop.yaml"  # its `blocks:` key is on line 4
    with pytest.raises(GraphError) as err:
        check_paths(Graph.load(loop), ports=["zzz.y"])
    assert (
        err.value.message
        == "'zzz.y': graph 'loop' has no block 'zzz' (blocks: drive, sum, neuron, delay, gain)"
    )
    assert str(err.value.where) == f"{loop}:4:1"


# ----- a recording that cannot be joined names its file -------------------------------------------
def test_a_failure_to_write_the_joined_recording_names_it_and_keeps_the_chunks(tmp_path, monkeypatch):
    from cpgflow.runtime import OutputError, recording

    path = tmp_path / "r.npz"
    w = RecordingWriter(path, flush_seconds=0.0)
    w.write(_ticks(0, 4))
    real = recording.write_atomic

    def full_disk(target, data):
        if target == path:
            raise OutputError("no space left on device", target, 28)
        return real(target, data)

    monkeypatch.setattr(recording, "write_atomic", full_disk)
    with pytest.raises(OutputError) as err:
        w.close()
    assert (err.value.filename, err.value.errno) == (str(path), 28)
    assert err.value.message.startswith("no space left on device; the 4 ticks written before are kept in")
    assert Recording.load(path).t.tolist() == [0, 1, 2, 3]  # the chunks are still there


# ----- wildcard probes and paths through subgraphs -------------------------------------------------
def _top(tmp_path, probes: str) -> Path:
    from conftest import GRAPHS

    (tmp_path / "sum_pair.yaml").write_text((GRAPHS / "valid" / "sum_pair.yaml").read_text())
    top = tmp_path / "top.yaml"
    top.write_text(
        "name: top\nblocks:\n  one: {type: Constant}\n  pair:\n    graph: sum_pair.yaml\n"
        f"    inputs: {{a: one.y, b: one.y}}\nprobes: {probes}\n"
    )
    return top


def test_a_wildcard_probe_names_every_output_of_a_subgraph_or_of_a_block_inside_it(tmp_path):
    flat = Graph.load(_top(tmp_path, "[pair.*, pair.add.*]")).validate()
    assert sorted(flat.probes) == ["pair.add.y", "pair.y"]


def test_a_wildcard_through_a_block_that_is_no_subgraph_is_located(tmp_path, capsys):
    top = _top(tmp_path, "[one.x.*]")
    assert main(["validate", str(top)]) == 2
    assert (
        capsys.readouterr().err.splitlines()[0] == f"{top}:7:10: 'one.x.*': 'one' is not a subgraph of 'top'"
    )


def test_a_missing_block_inside_a_subgraph_is_reported_at_the_graph_line_that_includes_it(tmp_path):
    from cpgflow.runtime import check_paths

    top = _top(tmp_path, "[]")
    with pytest.raises(GraphError) as err:
        check_paths(Graph.load(top), ports=["pair.zzz.y"])
    assert str(err.value) == f"{top}:5:12: 'pair.zzz.y': graph 'sum_pair' has no block 'zzz' (blocks: add)"


def test_a_control_character_is_located_by_line_and_column_after_a_leading_blank_line(tmp_path, capsys):
    f = tmp_path / "c.yaml"
    f.write_bytes(b'\nname: t\nblocks: {a: {type: Gain, doc: "x\x01"}}\n')
    assert main(["validate", str(f)]) == 2
    err = capsys.readouterr().err.splitlines()[0]
    assert err == f"{f}:3:33: control character U+0001 in a text file (is it a binary file?)"


# ----- a block's doc and a bad default survive a round trip / are located ---------------------------
def test_a_block_doc_given_in_code_is_saved_and_loaded_back(tmp_path):
    g = Graph()
    g.add("a", "Constant", {"value": 1.0}, doc="the drive")
    g.save(tmp_path / "g.yaml")
    assert Graph.load(tmp_path / "g.yaml").nodes["a"].doc == "the drive"


def test_a_float_default_of_an_int_input_is_reported_at_its_default(tmp_path, capsys):
    f = tmp_path / "d.yaml"
    f.write_text("name: t\ninputs:\n  n: {dtype: int64, default: 1.5}\nblocks:\n  g: {type: Gain}\n")
    assert main(["validate", str(f)]) == 2
    err = capsys.readouterr().err.splitlines()[0]
    assert err == f"{f}:3:30: input 'n': default 1.5 of an int64 input: 1.5 is not an int"


def test_a_chunk_that_cannot_be_written_is_named(tmp_path, monkeypatch):
    from cpgflow.runtime import OutputError, recording

    w = RecordingWriter(tmp_path / "r.npz", flush_seconds=0.0)

    def full_disk(target, data):
        raise OutputError("no space left on device", target, 28)

    monkeypatch.setattr(recording, "write_atomic", full_disk)
    with pytest.raises(OutputError) as err:
        w.write(_ticks(0, 3))
    assert (err.value.filename, err.value.errno) == (str(w.folder / "chunk-000000.npz"), 28)
    assert err.value.message == "no space left on device; no ticks were written before"
