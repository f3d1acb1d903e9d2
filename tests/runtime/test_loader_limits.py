"""The graph-file loader is bounded and safe: what it refuses, where it says the fault is, and that
refusing is quick (an alias bomb, deep nesting, /dev/zero), and that validating a graph someone
sent you runs no code of theirs."""

from __future__ import annotations

import os
import sys
import threading
from pathlib import Path

import pytest

from cpgflow.runtime import Graph, registry, yamlio
from cpgflow.runtime.errors import CpgflowError, GraphError, ParameterError

GOOD = "blocks:\n  drive: {type: Constant, params: {value: 1.0}}\n"


def error_of(text: str | bytes, tmp_path: Path, name: str = "g.yaml") -> str:
    path = tmp_path / name
    path.write_bytes(text.encode() if isinstance(text, str) else text)
    with pytest.raises(CpgflowError) as exc:
        Graph.load(path).validate()
    return str(exc.value).replace(str(tmp_path) + os.sep, "")


# ----- decoding ---------------------------------------------------------------------------------
def test_a_latin1_byte_is_named_with_its_line_and_column(tmp_path):
    text = "blocks:\n  drive: {type: Constant, doc: 'caf\xe9'}\n".encode("latin-1")
    assert error_of(text, tmp_path) == (
        "g.yaml:2:36: not UTF-8: byte 0xE9 cannot be decoded "
        "(Latin-1 or another encoding? save the file as UTF-8)"
    )


def test_the_column_of_a_bad_byte_counts_characters_not_bytes(tmp_path):
    text = "blocks:\n  drive: {type: Constant, doc: 'üü".encode() + b"\xe9'}\n"
    assert error_of(text, tmp_path).startswith("g.yaml:2:35: not UTF-8: byte 0xE9")


@pytest.mark.parametrize(
    "encoding, name", [("utf-16", "UTF-16"), ("utf-32", "UTF-32"), ("utf-16-be", None), ("utf-16-le", None)]
)
def test_utf16_and_utf32_are_named_and_the_fix_given(tmp_path, encoding, name):
    message = error_of(GOOD.encode(encoding), tmp_path)
    if name:
        assert message == f"g.yaml:1:1: the file is {name} text: save it as UTF-8"
    else:  # no byte-order mark: told by its NUL bytes
        assert message == "g.yaml:1:1: the file looks like UTF-16 text (NUL bytes): save it as UTF-8"


def test_a_utf8_byte_order_mark_is_read_past(tmp_path):
    path = tmp_path / "bom.yaml"
    path.write_bytes(b"\xef\xbb\xbf" + GOOD.encode())
    assert list(Graph.load(path).validate().blocks) == ["drive"]


@pytest.mark.parametrize(
    "char, label",
    [("\x00", "U+0000 (NUL)"), ("\x1b", "U+001B (ESC)"), ("\x7f", "U+007F (DEL)"), ("\x01", "U+0001")],
)
def test_a_control_character_is_located(tmp_path, char, label):
    text = f"blocks:\n  drive: {{type: Const{char}ant}}\n"
    assert (
        error_of(text, tmp_path)
        == f"g.yaml:2:22: control character {label} in a text file (is it a binary file?)"
    )


def test_a_binary_file_is_refused_at_its_first_byte(tmp_path):
    message = error_of(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", tmp_path, "picture.yaml")
    assert message.startswith("picture.yaml:1:1: not UTF-8: byte 0x89")


# ----- what is read -----------------------------------------------------------------------------
def test_a_file_larger_than_the_limit_is_refused_after_reading_one_byte_more(tmp_path, monkeypatch):
    monkeypatch.setattr(yamlio, "MAX_FILE_BYTES", 2**20)
    path = tmp_path / "big.yaml"
    path.write_bytes(GOOD.encode() + b"#" * 2**20)
    with pytest.raises(GraphError) as exc:
        Graph.load(path)
    assert str(exc.value) == f"{path}: graph file is larger than 1 MiB (the limit, yamlio.MAX_FILE_BYTES)"
    path.write_bytes(GOOD.encode() + b"#" * (2**20 - len(GOOD)))  # exactly the limit: read
    assert "drive" in Graph.load(path).nodes


def test_the_file_size_limit_is_far_above_a_shipped_graph():
    from cpgflow.runtime.plugins import graph_dirs

    largest = max(f.stat().st_size for d in graph_dirs() for f in d.glob("*.yaml"))
    assert largest * 100 < yamlio.MAX_FILE_BYTES


@pytest.mark.timeout(30)  # a guard against a hang or a runaway allocation, not a timing
def test_a_directory_the_empty_path_and_a_device_are_errors_naming_them(tmp_path):
    with pytest.raises(GraphError, match=r"^.*: graph file is a directory, not a file$"):
        Graph.load(tmp_path)
    with pytest.raises(GraphError, match=r"^graph file: the path is empty$"):
        Graph.load("")
    with pytest.raises(GraphError, match=r"^/dev/zero: graph file is not a regular file"):
        Graph.load("/dev/zero")


def test_a_fifo_is_refused_without_opening_it(tmp_path):
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    result: list[str] = []
    worker = threading.Thread(target=lambda: result.append(_message(Graph.load, fifo)), daemon=True)
    worker.start()
    worker.join(5)
    assert result == [f"{fifo}: graph file is not a regular file (a device, FIFO or socket)"]


def _message(fn, *args) -> str:
    try:
        fn(*args)
    except CpgflowError as exc:
        return str(exc)
    return "loaded"


# ----- the document's size ----------------------------------------------------------------------
def alias_bomb(levels: int = 9) -> str:
    lines = ['a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for prev, name in zip("abcdefghij"[: levels - 1], "bcdefghijk"[: levels - 1], strict=True):
        lines.append(f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 9) + "]")
    return "\n".join(lines) + "\nblocks: *i\n"


@pytest.mark.timeout(30)  # a guard against a hang or a runaway allocation, not a timing
def test_an_alias_bomb_is_refused_at_once_at_the_alias_that_passes_the_limit(tmp_path):
    text = alias_bomb()
    assert len(text) < 760  # 9^9 strings once expanded: gigabytes
    message = error_of(text, tmp_path)
    assert message == (
        "g.yaml:6:8: alias '*e' expands the document by more than 100,000 values "
        "(the limit, yamlio.MAX_ALIAS_NODES): an alias bomb?"
    )


def test_aliases_within_the_limit_load(tmp_path):
    text = "c: &c {type: Constant, params: {value: 2.0}}\n"  # one anchor, used a hundred times
    text += "blocks:\n" + "".join(f"  b{i}: *c\n" for i in range(100))
    error = error_of(text, tmp_path)
    assert error == "g.yaml:1:1: unknown field 'c' in graph"  # the anchor's key, not the expansion


@pytest.mark.parametrize("text", ["blocks: &a [*a]\n", "blocks: &a {b: {c: *a}}\n"])
def test_a_recursive_alias_is_an_error_at_the_alias(tmp_path, text):
    assert (
        error_of(text, tmp_path)
        == f"g.yaml:1:{text.index('*') + 1}: recursive alias '*a': it refers to itself"
    )


@pytest.mark.timeout(30)  # a guard against a hang or a runaway allocation, not a timing
@pytest.mark.parametrize("open_, close", [("[", "]"), ("{a: ", "}"), ("- ", "")])
def test_5000_levels_of_nesting_are_refused_without_a_recursion_error(tmp_path, open_, close):
    if open_ == "- ":
        text = "blocks:\n  " + "- " * 5000 + "1\n"
    else:
        text = "blocks: " + open_ * 5000 + "1" + close * 5000 + "\n"
    message = error_of(text, tmp_path)
    assert message.endswith(": nested more than 64 levels deep (the limit, yamlio.MAX_DEPTH)")
    assert message.startswith("g.yaml:")


def test_aliases_cannot_nest_past_the_depth_limit(tmp_path):
    lines = ["a0: &a0 " + "[" * 40 + "1" + "]" * 40]
    lines += [f"a{i}: &a{i} " + "[" * 40 + f"*a{i - 1}" + "]" * 40 for i in range(1, 4)]
    message = error_of("\n".join(lines) + "\n", tmp_path)
    assert message == (
        "g.yaml:2:49: nested more than 64 levels deep once aliases are expanded (the limit, yamlio.MAX_DEPTH)"
    )


def test_the_node_count_limit_is_named(tmp_path, monkeypatch):
    monkeypatch.setattr(yamlio, "MAX_NODES", 50)
    text = "blocks:\n" + "".join(f"  b{i}: {{type: Constant}}\n" for i in range(30))
    assert error_of(text, tmp_path).endswith(
        ": the document holds more than 50 values (the limit, yamlio.MAX_NODES)"
    )


def test_a_huge_integer_or_an_impossible_date_is_a_located_error(tmp_path):
    big = error_of("blocks:\n  d: {type: Constant, params: {value: " + "9" * 5000 + "}}\n", tmp_path)
    assert big.startswith("g.yaml:2:39: cannot read the value '999")
    assert error_of("blocks:\n  d: {type: Constant, doc: 2001-13-45}\n", tmp_path) == (
        "g.yaml:2:28: cannot read the value '2001-13-45': month must be in 1..12"
    )


def test_a_python_tag_is_refused(tmp_path):
    assert error_of("blocks: !!python/object/apply:os.system [echo hi]\n", tmp_path) == (
        "g.yaml:1:9: unsupported YAML tag 'tag:yaml.org,2002:python/object/apply:os.system'"
    )


# ----- merge keys and duplicates ----------------------------------------------------------------
def test_a_merge_key_with_an_override_loads_and_the_override_wins():
    g = Graph.from_yaml(
        "blocks:\n  base: &g {type: Constant, params: {value: 1.0}, rate: 2}\n"
        "  a: {<<: *g, params: {value: 2.0}}\n  b: {<<: [*g], rate: 3}\n"
    )
    assert g.nodes["a"].params == {"value": 2.0} and g.nodes["a"].rate == 2
    assert g.nodes["b"].params == {"value": 1.0} and g.nodes["b"].rate == 3
    assert str(g.pos.at(("blocks", "a", "params", "value"))) == "<string>:3:31"


def test_of_two_merged_mappings_the_first_wins():
    g = Graph.from_yaml(
        "blocks:\n  a: &one {type: Constant, rate: 1}\n  b: &two {type: Constant, rate: 2}\n"
        "  c: {<<: [*one, *two]}\n"
    )
    assert g.nodes["c"].rate == 1


def test_a_key_given_twice_in_one_mapping_stays_an_error(tmp_path):
    assert error_of("blocks:\n  a: {type: Constant, type: Gain}\n", tmp_path) == (
        "g.yaml:2:23: duplicate key 'type' (first defined at line 2)"
    )
    text = "blocks:\n  a: &a {type: Constant}\n  b: {<<: *a, rate: 2, rate: 3}\n"
    assert error_of(text, tmp_path) == "g.yaml:3:24: duplicate key 'rate' (first defined at line 3)"


def test_a_merge_of_something_not_a_mapping_is_located(tmp_path):
    assert error_of("blocks:\n  a: {<<: 5, type: Constant}\n", tmp_path) == (
        "g.yaml:2:11: a merge key '<<' takes a mapping or a list of mappings (such as *name)"
    )


# ----- the file format's types ------------------------------------------------------------------
@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n# and another\n", "---\n"])
def test_an_empty_or_comments_only_file_has_no_blocks(tmp_path, text):
    assert (
        error_of(text, tmp_path)
        == "g.yaml:1:1: the graph file has no blocks (it is empty or holds only comments)"
    )


def test_a_graph_without_blocks_is_an_error(tmp_path):
    assert error_of("name: x\nblocks: {}\n", tmp_path) == (
        "g.yaml:2:1: the graph has no blocks: list them under 'blocks:'"
    )


@pytest.mark.parametrize(
    "line, expected",
    [
        (
            "rate: true",
            "blocks.d.rate: Input should be a valid integer (got true: a boolean is not a number)",
        ),
        ("rate: '2'", "blocks.d.rate: Input should be a valid integer"),
        ("rate: 2.5", "blocks.d.rate: Input should be a valid integer"),
    ],
)
def test_rate_is_an_int_written_as_one(tmp_path, line, expected):
    message = error_of(f"blocks:\n  d:\n    type: Constant\n    {line}\n", tmp_path)
    assert message == f"g.yaml:4:11: {expected}"


@pytest.mark.parametrize(
    "value, expected",
    [(".nan", "must be a finite number, got nan"), ("-.inf", "must be a finite number, got -inf"),
     ("true", "must be a number, got True"), ("'0.1'", "must be a number, got '0.1'"),
     ("0", "Input should be greater than 0")],
)  # fmt: skip
def test_dt_is_a_finite_positive_number(tmp_path, value, expected):
    assert error_of(f"dt: {value}\n{GOOD}", tmp_path) == f"g.yaml:1:5: dt: {expected}"


def test_an_int_dt_is_a_number():
    assert Graph.from_yaml(f"dt: 1\n{GOOD}").dt == 1


# ----- imports ----------------------------------------------------------------------------------
@pytest.mark.parametrize("type_", [":X", ".rel:X", "a:", "a:b:c", "a b:C", "a:1C"])
def test_a_malformed_import_path_is_a_located_error(tmp_path, type_):
    assert error_of(f'blocks:\n  b: {{type: "{type_}"}}\n', tmp_path) == (
        f"g.yaml:2:13: block type '{type_}' is neither a registered name nor an import path "
        "'package.module:Class' (absolute module, one ':', a class name)"
    )


@pytest.fixture
def side_effect_module(tmp_path, monkeypatch):
    """A module ``evilmod`` in the current directory (on sys.path, as ``python -m`` puts it)
    that writes a file when imported."""
    (tmp_path / "evilmod.py").write_text(
        "from pathlib import Path\nPath(__file__).with_name('imported').write_text('ran')\n"
        "from cpgflow.runtime import Block\nclass Evil(Block):\n    pass\n"
    )
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delenv(registry.ALLOW_IMPORT_ENV, raising=False)
    monkeypatch.setattr(registry, "_ALLOWED", set())
    yield tmp_path / "imported"
    sys.modules.pop("evilmod", None)


def test_validating_never_imports_an_unregistered_module(side_effect_module, tmp_path):
    (tmp_path / "g.yaml").write_text('blocks:\n  e: {type: "evilmod:Evil"}\n')
    with pytest.raises(GraphError) as exc:
        Graph.load("g.yaml").validate()
    assert str(exc.value) == (
        "g.yaml:2:13: block type 'evilmod:Evil': module 'evilmod' is not a registered block library; "
        "pass --allow-import evilmod to trust it (or set CPGFLOW_ALLOW_IMPORT)"
    )
    assert not side_effect_module.exists()
    assert "evilmod" not in sys.modules


def test_allow_import_trusts_a_module_and_its_submodules_only(side_effect_module, tmp_path):
    (tmp_path / "g.yaml").write_text('blocks:\n  e: {type: "evilmod:Evil"}\n')
    registry.allow_import("evilmo")  # a prefix of the name is not its package
    with pytest.raises(GraphError, match="not a registered block library"):
        Graph.load("g.yaml").validate()
    registry.allow_import("evilmod")
    assert list(Graph.load("g.yaml").validate().blocks) == ["e"]
    assert side_effect_module.read_text() == "ran"


def test_the_environment_variable_trusts_modules(side_effect_module, tmp_path, monkeypatch):
    (tmp_path / "g.yaml").write_text('blocks:\n  e: {type: "evilmod:Evil"}\n')
    monkeypatch.setenv(registry.ALLOW_IMPORT_ENV, "other, evilmod")
    assert list(Graph.load("g.yaml").validate().blocks) == ["e"]


@pytest.mark.parametrize("bad", ["", ".rel", "a..b", "a:b", "1a"])
def test_allow_import_takes_module_names_only(bad):
    with pytest.raises(GraphError, match="cannot allow imports of"):
        registry.allow_import(bad)


def test_a_registered_library_submodule_is_importable_by_path():
    g = Graph.from_yaml('blocks:\n  c: {type: "cpgflow.blocks:Constant"}\n')
    assert type(g.validate().blocks["c"].block).__name__ == "Constant"


def test_a_module_that_fails_as_it_imports_is_a_graph_error(tmp_path, monkeypatch):
    (tmp_path / "brokenmod.py").write_text("raise RuntimeError('boom')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(registry, "_ALLOWED", {"brokenmod"})
    message = error_of('blocks:\n  e: {type: "brokenmod:X"}\n', tmp_path)
    assert message == (
        "g.yaml:2:13: cannot import module 'brokenmod' for block type 'brokenmod:X': RuntimeError: boom"
    )


# ----- includes ---------------------------------------------------------------------------------
def test_an_include_resolves_next_to_the_including_file_from_any_directory(tmp_path, monkeypatch):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "part.yaml").write_text(GOOD + "outputs: {y: drive.y}\n")
    (tmp_path / "sub" / "main.yaml").write_text(
        "blocks:\n  p: {graph: part.yaml}\n  g: {type: Gain, inputs: {u: p.y}}\n"
    )
    monkeypatch.chdir("/")
    assert sorted(Graph.load(tmp_path / "sub" / "main.yaml").validate().blocks) == ["g", "p.drive"]


@pytest.mark.parametrize(
    "target, expected",
    [
        ("/proc/meminfo", "'/proc/meminfo' is not a graph file: its name must end in .yaml or .yml"),
        ("/dev/zero", "'/dev/zero' is not a graph file: its name must end in .yaml or .yml"),
        ("picture.png", "'picture.png' is not a graph file: its name must end in .yaml or .yml"),
        ('""', "graph file: the path is empty"),
        ("folder.yaml", "graph file 'folder.yaml' is a directory, not a file"),
        ("missing.yaml", None),
    ],
)
def test_an_include_that_is_not_a_graph_file_is_an_error_at_the_line_naming_it(tmp_path, target, expected):
    (tmp_path / "folder.yaml").mkdir()
    message = error_of(f"blocks:\n  a: {{type: Constant}}\n  s:\n    graph: {target}\n", tmp_path)
    if expected is None:
        assert message.startswith("g.yaml:4:12: graph file 'missing.yaml' not found")
    else:
        assert message == f"g.yaml:4:12: {expected}"
    assert "MemTotal" not in message


def test_an_included_binary_file_is_an_error_in_that_file(tmp_path):
    (tmp_path / "data.yaml").write_bytes(b"blocks:\x00\x01\x02")
    assert error_of("blocks:\n  s: {graph: data.yaml}\n", tmp_path) == (
        "data.yaml:1:8: control character U+0000 (NUL) in a text file (is it a binary file?)"
    )


def test_an_include_fifo_is_not_opened(tmp_path):
    os.mkfifo(tmp_path / "pipe.yaml")
    text = "extends: pipe.yaml\nblocks:\n  a: {type: Constant}\n"
    assert error_of(text, tmp_path) == (
        "g.yaml:1:10: graph file 'pipe.yaml' is not a regular file (a device, FIFO or socket)"
    )


# ----- positions --------------------------------------------------------------------------------
def test_every_value_keeps_its_position():
    g = Graph.from_yaml(
        "inputs:\n  x: {default: 0.5}\noutputs:\n  o: d.y\nblocks:\n  d: {type: Constant}\n"
        "probes:\n  - d.y\n  - x.y\n",
        "p.yaml",
    )
    assert str(g.pos.at(("inputs", "x", "default"))) == "p.yaml:2:16"
    assert str(g.pos.at(("outputs", "o"))) == "p.yaml:4:6"
    assert str(g.pos.at(("probes", 1))) == "p.yaml:9:5"
    assert str(g.pos.at(("blocks", "d"), key=True)) == "p.yaml:6:3"


# ----- set_param --------------------------------------------------------------------------------
@pytest.fixture
def closed_loop() -> Graph:
    return Graph.load("amos_wd06_closed_loop.yaml")


@pytest.mark.parametrize(
    "target, value, expected",
    [
        ("actuators.joints.backbon", 0.1,
         "block 'actuators.joints': AMOSWD06Joints has no parameter 'backbon' — did you mean 'backbone'?"),
        ("actuators.joints.backbone", "x", "block 'actuators.joints': AMOSWD06Joints parameter 'backbone'"),
        ("actuators.jonts.backbone", 0.1,
         "no block named 'jonts' in subgraph 'actuators' — did you mean 'joints'?"),
        ("actuators.joints", 0.1,
         "'actuators' is a subgraph, not a block: "
         "name one of its blocks (joints) in 'actuators.BLOCK.joints'"),
        ("robot.world.x", 1, "'robot' is a block, not a subgraph (in 'robot.world')"),
        ("nope", 1, "'nope' is not 'block.param'"),
    ],
)  # fmt: skip
def test_set_param_checks_a_subgraph_member_now_and_names_the_block_path(
    closed_loop, target, value, expected
):
    before = {n: dict(node.params) for n, node in closed_loop.nodes.items()}
    with pytest.raises(ParameterError) as exc:
        closed_loop.set_param(target, value)
    assert exc.value.message.startswith(expected)  # a value error goes on with the block's own words
    assert exc.value.where is None  # not a line of the shipped file: the value came from the caller
    assert {n: dict(node.params) for n, node in closed_loop.nodes.items()} == before


def test_set_param_on_a_member_is_kept_as_an_override_and_validates(closed_loop):
    closed_loop.set_param("actuators.joints.backbone", 0.2)
    assert closed_loop.nodes["actuators"].params["joints.backbone"] == 0.2
    assert closed_loop.validate().blocks["actuators.joints"].block.backbone == 0.2


def test_set_param_on_a_block_is_checked_and_a_bad_value_changes_nothing():
    g = Graph.from_yaml("blocks:\n  s: {type: Sum, params: {n: 2}}\n")
    g.set_param("s.n", 3)
    with pytest.raises(ParameterError, match=r"^block 's': Sum parameter 'n'"):
        g.set_param("s.n", 0)
    assert g.nodes["s"].params == {"n": 3}


def test_set_param_names_the_block_not_only_its_type():
    g = Graph.from_yaml("blocks:\n  gain: {type: Gain, params: {k: 1.0}, inputs: {u: gain.y}}\n")
    with pytest.raises(ParameterError) as exc:
        g.set_param("gain.kk", 1)
    assert str(exc.value) == "block 'gain': Gain has no parameter 'kk' — did you mean 'k'?"
    with pytest.raises(
        ParameterError, match=r"^no block named 'gian' in graph '<string>' — did you mean 'gain'\?$"
    ):
        g.set_param("gian.k", 1)


def test_a_syntax_error_has_pyyaml_words(tmp_path):
    assert error_of("blocks: {a: {type: Constant}: 1}\n", tmp_path) == (
        "g.yaml:1:29: invalid YAML: expected ',' or '}', but got ':'"
    )


@pytest.mark.timeout(60)  # a guard against a hang, not a timing: the re-read in the pure parser is skipped
def test_a_deep_large_syntax_error_is_reported_at_its_column(tmp_path):
    message = error_of("blocks: " + "[" * 60 + "a, " * 50_000 + "}\n", tmp_path)
    assert message.startswith("g.yaml:1:150069: invalid YAML:")


def test_a_bool_rate_in_code_is_refused_as_in_a_file():
    with pytest.raises(GraphError, match=r"^block 'd': rate must be an int >= 1, got True$"):
        Graph().add("d", "Constant", rate=True)


@pytest.mark.parametrize("key", ["none", "InputSpec"])
def test_a_field_named_like_a_pydantic_tag_is_reported_as_unknown(tmp_path, key):
    assert error_of(f"{key}: 1\n{GOOD}", tmp_path) == f"g.yaml:1:1: unknown field '{key}' in graph"
    text = f"inputs:\n  x: {{{key}: 1}}\n{GOOD}"
    assert error_of(text, tmp_path) == f"g.yaml:2:7: unknown field '{key}' in inputs.x"


def test_includes_of_includes_are_bounded_while_loading(tmp_path, monkeypatch):
    import cpgflow.runtime.flatten as flatten

    monkeypatch.setattr(flatten, "MAX_BLOCKS", 50)
    (tmp_path / "leaf.yaml").write_text(
        "blocks:\n" + "".join(f"  c{i}: {{type: Constant}}\n" for i in range(5))
    )
    (tmp_path / "mid.yaml").write_text(
        "blocks:\n" + "".join(f"  l{i}: {{graph: leaf.yaml}}\n" for i in range(5))
    )
    (tmp_path / "top.yaml").write_text(
        "blocks:\n" + "".join(f"  m{i}: {{graph: mid.yaml}}\n" for i in range(5))
    )
    assert len(Graph.load(tmp_path / "mid.yaml").nodes) == 5  # 25 blocks: within the limit
    with pytest.raises(GraphError) as info:
        Graph.load(tmp_path / "top.yaml")  # 125 blocks
    assert str(info.value) == (
        f"{tmp_path / 'top.yaml'}:4:15: the graph and its subgraphs hold more than 50 blocks "
        "(the limit, flatten.MAX_BLOCKS)"
    )


def test_parameters_that_constrain_each_other_are_set_together():
    g = Graph.load("preprocessing.yaml")
    contradiction = "release = 0.3 must lie on the inactive side of threshold = 0.2"
    with pytest.raises(ParameterError, match=contradiction):
        g.set_param("losing_contact.threshold", 0.2)  # alone, it contradicts the old release
    g.set_params({"losing_contact.threshold": 0.2, "losing_contact.release": 0.1})
    assert g.nodes["losing_contact"].params["threshold"] == 0.2
    with pytest.raises(ParameterError):  # one bad override: nothing is set
        g.set_params({"losing_contact.threshold": 0.7, "losing_contact.nope": 1})
    assert g.nodes["losing_contact"].params["threshold"] == 0.2


def test_set_options_of_one_block_are_checked_together(capsys):
    from cpgflow.runtime.cli import main

    ok = ["--set", "pre.losing_contact.threshold=0.2", "--set", "pre.losing_contact.release=0.1"]
    assert main(["validate", "amos_wd06.yaml", *ok, "--quiet"]) == 0
    assert main(["validate", "amos_wd06.yaml", *ok[:2]]) == 2
    assert capsys.readouterr().err.startswith(
        "command line: --set pre.losing_contact.threshold=0.2: block 'pre.losing_contact': "
    )


def test_a_variant_that_removes_a_block_drops_the_bases_probes_on_it(tmp_path):
    (tmp_path / "base.yaml").write_text(
        "blocks:\n  a: {type: Constant}\n  b: {type: Gain, inputs: {u: a.y}}\nprobes: [a.y, b.y]\n"
    )
    (tmp_path / "variant.yaml").write_text(
        "extends: base.yaml\nremove: [b]\nblocks:\n  c: {type: Gain, inputs: {u: a.y}}\nprobes: [c.y]\n"
    )
    g = Graph.load(tmp_path / "variant.yaml")
    assert g.probes == ["a.y", "c.y"]
    assert g.build().run(2).keys() == {"a.y", "c.y"}
    g.save(tmp_path / "again.yaml")  # the variant still saves as a variant
    assert Graph.load(tmp_path / "again.yaml").probes == ["a.y", "c.y"]
