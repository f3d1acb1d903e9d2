"""yamlio: where an aliased value is located, and which syntax errors get PyYAML's clearer message
(small texts of at most 16 levels of flow brackets) and which keep libyaml's."""

from __future__ import annotations

import pytest

from cpgflow.runtime import yamlio
from cpgflow.runtime.errors import GraphError, Location
from cpgflow.runtime.yamlio import check_text, decode, load_yaml, load_yaml_file, read_text

BAD = "1 : 2 }"  # a '}' where a ']' is expected


def message(text: str) -> str:
    with pytest.raises(GraphError) as err:
        load_yaml(text, "f.yaml")
    return str(err.value)


def test_an_aliased_value_is_located_at_its_alias_and_its_insides_at_the_anchor():
    data, pos = load_yaml("a: &x {k: 1}\nb: *x\nc: [*x]\n", "f.yaml")
    assert data == {"a": {"k": 1}, "b": {"k": 1}, "c": [{"k": 1}]}
    assert (pos.values[("b",)], pos.values[("c", 0)]) == ((2, 4), (3, 5))
    assert (pos.values[("b", "k")], pos.keys[("b", "k")]) == ((1, 11), (1, 8))
    assert str(pos.at(("c", 0, "k"))) == "f.yaml:1:11"


@pytest.mark.parametrize(
    "levels, expected",
    [
        (15, "f.yaml:1:25: invalid YAML: expected ',' or ']', but got '}'"),
        (16, "f.yaml:1:26: invalid YAML: expected ',' or ']', but got '}'"),
        (17, "f.yaml:1:27: invalid YAML: did not find expected ',' or ']'"),
    ],
)
def test_up_to_16_levels_of_flow_brackets_the_syntax_error_is_pyyamls(levels, expected):
    assert message("a: " + "[" * levels + BAD + "]" * levels + "\n") == expected


def test_closed_brackets_do_not_count_to_the_depth():
    flat = "a: [" + ", ".join(["[]"] * 20) + "]\n"
    assert (
        message(flat + "b: [" + BAD + "]\n") == "f.yaml:2:11: invalid YAML: expected ',' or ']', but got '}'"
    )


def test_closing_brackets_before_any_open_one_do_not_lower_the_depth():
    text = "# ]]]]\na: " + "[" * 17 + BAD + "]" * 17 + "\n"
    assert message(text) == "f.yaml:2:27: invalid YAML: did not find expected ',' or ']'"


def test_brackets_inside_quotes_count_too():
    text = 'a: "' + "[" * 17 + '"\nb: [' + BAD + "]\n"
    assert message(text) == "f.yaml:2:11: invalid YAML: did not find expected ',' or ']'"


@pytest.mark.parametrize(
    "text, expected",
    [
        ("a: {[1]: 2}\n", "f.yaml:1:5: a mapping key must be a name or a number, not a mapping or a list"),
        ("a:\n  ~: 1\n", "f.yaml:2:3: a mapping key is empty (null): give it a name"),
        ("a: {yes: 1}\n", "f.yaml:1:5: key 'yes' reads as the boolean True in YAML; quote it ('yes')"),
        (
            "a: {2020-01-01: 1}\n",
            "f.yaml:1:5: a mapping key must be a name or a number, got the date '2020-01-01' (quote it)",
        ),
        ("a: 1\nb: 2\na: 3\n", "f.yaml:3:1: duplicate key 'a' (first defined at line 1)"),
        ("a: 2020-13-01\n", "f.yaml:1:4: cannot read the value '2020-13-01': month must be in 1..12"),
        (
            "a: " + "9" * 5000 + "\n",
            "f.yaml:1:4: cannot read the value '" + "9" * 37 + "...': a number of 5,000 digits is too long",
        ),
        (
            "x: &a {k: 1}\ny: {<<: [*a, 3]}\n",
            "f.yaml:2:14: a merge key '<<' takes a mapping or a list of mappings (such as *name)",
        ),
        (
            "x: &a {k: 1}\ny: {<<: 3}\n",
            "f.yaml:2:9: a merge key '<<' takes a mapping or a list of mappings (such as *name)",
        ),
        (
            "a:\n\tb: 1\n",
            "f.yaml:2:1: invalid YAML: found character '\\t' that cannot start any token"
            " (a tab: YAML indents with spaces)",
        ),
        ("a: {b: 1\n", "f.yaml:2:1: invalid YAML: expected ',' or '}', but got '<stream end>'"),
        ("a: b: c\n", "f.yaml:1:5: invalid YAML: mapping values are not allowed here"),
        (
            'a: "\\uZZZZ"\n',
            "f.yaml:1:7: invalid YAML: expected escape sequence of 4 hexadecimal numbers, but found 'Z'",
        ),
    ],
)
def test_a_document_that_is_no_graph_data_is_a_located_error(text, expected):
    assert message(text) == expected


@pytest.mark.parametrize(
    "text, data",
    [
        ("a: &k x\n*k : 1\n", {"a": "x", "x": 1}),  # an aliased key
        ("a: {true: 1, 2: 2, 1.5: 3, b: 4}\n", {"a": {True: 1, 2: 2, 1.5: 3, "b": 4}}),
        (
            "a: {False: 0, TRUE: 1}\n",
            {"a": {False: 0, True: 1}},
        ),  # true and false, of any case, are fine keys
        ("a: [1,\n\t2]\n", {"a": [1, 2]}),  # a tab inside flow brackets is whitespace
        ("a: !!set {x}\nb: !!omap [x: 1]\n", {"a": {"x": None}, "b": [{"x": 1}]}),
        ("\ufeffa: 1\n", {"a": 1}),
        ("- a\n- b\n", ["a", "b"]),
        ("# only a comment\n", None),
        ("", None),
    ],
)
def test_what_loads(text, data):
    assert load_yaml(text, "f.yaml")[0] == data


# ----- bytes to text -------------------------------------------------------------------------------
NOT_UTF8 = "cannot be decoded (Latin-1 or another encoding? save the file as UTF-8)"


@pytest.mark.parametrize(
    "data, where, expected",
    [
        (b"\x00\x00\xfe\xffx", "f.yaml:1:1", "the file is UTF-32 text: save it as UTF-8"),
        (b"\xff\xfe\x00\x00x", "f.yaml:1:1", "the file is UTF-32 text: save it as UTF-8"),
        (b"\xfe\xffx", "f.yaml:1:1", "the file is UTF-16 text: save it as UTF-8"),
        (b"\xff\xfex", "f.yaml:1:1", "the file is UTF-16 text: save it as UTF-8"),
        (b"a\x00", "f.yaml:1:1", "the file looks like UTF-16 text (NUL bytes): save it as UTF-8"),
        (b"\x00a", "f.yaml:1:1", "the file looks like UTF-16 text (NUL bytes): save it as UTF-8"),
        (b"a: 1\nb: \xe9t\n", "f.yaml:2:4", f"not UTF-8: byte 0xE9 {NOT_UTF8}"),
        (b"\xc3\xa9\xe9", "f.yaml:1:2", f"not UTF-8: byte 0xE9 {NOT_UTF8}"),  # columns count characters
        (b"ab\n\n\xff", "f.yaml:3:1", f"not UTF-8: byte 0xFF {NOT_UTF8}"),
    ],
)
def test_bytes_that_are_no_utf8_are_named_at_their_place(data, where, expected):
    with pytest.raises(GraphError) as err:
        decode(data, "f.yaml")
    assert (str(err.value.where), err.value.message) == (where, expected)


@pytest.mark.parametrize(
    "data, text", [(b"\x00\x00", "\x00\x00"), (b"a", "a"), (b"", ""), (b"\xef\xbb\xbfa: 1", "a: 1")]
)
def test_utf8_is_decoded_past_its_byte_order_mark(data, text):
    assert decode(data, "f.yaml") == text


@pytest.mark.parametrize(
    "text, where, expected",
    [
        ("a\x00", "f.yaml:1:2", "control character U+0000 (NUL) in a text file (is it a binary file?)"),
        (
            "ab\ncd\x08",
            "f.yaml:2:3",
            "control character U+0008 (backspace) in a text file (is it a binary file?)",
        ),
        (
            "\n\n  \x0b",
            "f.yaml:3:3",
            "control character U+000B (vertical tab) in a text file (is it a binary file?)",
        ),
        ("\x0c", "f.yaml:1:1", "control character U+000C (form feed) in a text file (is it a binary file?)"),
        ("\x1b", "f.yaml:1:1", "control character U+001B (ESC) in a text file (is it a binary file?)"),
        ("\x7f", "f.yaml:1:1", "control character U+007F (DEL) in a text file (is it a binary file?)"),
        ("\x01", "f.yaml:1:1", "control character U+0001 in a text file (is it a binary file?)"),
    ],
)
def test_a_control_character_is_named_at_its_line_and_column(text, where, expected):
    with pytest.raises(GraphError) as err:
        check_text(text, "f.yaml")
    assert (str(err.value.where), err.value.message) == (where, expected)


def test_a_text_may_be_as_long_as_the_limit(monkeypatch):
    monkeypatch.setattr(yamlio, "MAX_FILE_BYTES", 2**20)
    assert check_text("a" * (2**20 - 2) + "\n\x85", "f.yaml") is None  # NEL is a line break, not a control
    with pytest.raises(GraphError) as err:
        check_text("a" * (2**20 + 1), "f.yaml")
    assert (str(err.value.where), err.value.message) == (
        "f.yaml",
        "larger than 1 MiB (the limit, yamlio.MAX_FILE_BYTES)",
    )


# ----- files ---------------------------------------------------------------------------------------
def test_a_file_may_be_as_large_as_the_limit(tmp_path, monkeypatch):
    monkeypatch.setattr(yamlio, "MAX_FILE_BYTES", 2**20)
    f = tmp_path / "g.yaml"
    f.write_bytes(b"#" * 2**20)
    assert read_text(f) == "#" * 2**20
    f.write_bytes(b"#" * (2**20 + 1))
    with pytest.raises(GraphError) as err:
        read_text(f, "world file")
    assert (str(err.value.where), err.value.message) == (
        str(f),
        "world file is larger than 1 MiB (the limit, yamlio.MAX_FILE_BYTES)",
    )


def read_error(*args, **kwargs) -> tuple[str, str]:
    with pytest.raises(GraphError) as err:
        read_text(*args, **kwargs)
    return str(err.value.where), err.value.message


def test_a_file_that_cannot_be_read_is_reported_at_the_path_or_where_it_was_named(tmp_path):
    line = Location("g.yaml", 3, 5)
    missing, folder = str(tmp_path / "nope.yaml"), str(tmp_path)
    assert read_error("") == ("None", "graph file: the path is empty")
    assert read_error("", "world file") == ("None", "world file: the path is empty")
    assert read_error(missing) == (missing, "cannot read graph file: No such file or directory")
    assert read_error(missing, "world file", line) == (
        "g.yaml:3:5",
        f"cannot read world file '{missing}': No such file or directory",
    )
    assert read_error(folder) == (folder, "graph file is a directory, not a file")
    assert read_error(folder, where=line) == (
        "g.yaml:3:5",
        f"graph file '{folder}' is a directory, not a file",
    )
    assert read_error("/dev/null") == (
        "/dev/null",
        "graph file is not a regular file (a device, FIFO or socket)",
    )


def test_load_yaml_file_reads_then_loads_with_positions_in_the_file(tmp_path):
    f = tmp_path / "g.yaml"
    f.write_bytes(b"\xef\xbb\xbfa:\n  b: 1\n")
    data, pos = load_yaml_file(f)
    assert data == {"a": {"b": 1}}
    assert str(pos.at(("a", "b"))) == f"{f}:2:6"
    assert str(pos.at(("a", "b"), key=True)) == f"{f}:2:3"
    assert str(pos.at(("a", "zz"))) == f"{f}:2:3"  # the nearest ancestor: the mapping under a:
    assert str(pos.at(("zz", 0))) == f"{f}:1:1"


@pytest.mark.parametrize(
    "text, expected",
    [
        # a closed '[]' brings the depth back to 0: 16 levels after it are 16
        (
            "a: []\nb: " + "[" * 16 + BAD + "]" * 16 + "\n",
            "f.yaml:2:26: invalid YAML: expected ',' or ']', but got '}'",
        ),
        # one bracket closed of 16 open, two opened: 17
        (
            "a: " + "[" * 15 + "[], [[" + BAD + "]" * 17 + "\n",
            "f.yaml:1:31: invalid YAML: did not find expected ',' or ']'",
        ),
    ],
)
def test_the_flow_depth_counts_each_bracket_once(text, expected):
    assert message(text) == expected


# ----- alias expansion counted value by value ------------------------------------------------------
def bomb_message(n: int) -> str:
    return (
        f"alias '*x' expands the document by more than {n} values (the limit, yamlio.MAX_ALIAS_NODES):"
        " an alias bomb?"
    )


@pytest.mark.parametrize(
    "text, limit, expected",
    [
        ("a: &x [1, 2, 3, 4]\nb: *x\nc: *x\n", 10, None),  # 5 values each: 10 in all
        ("a: &x [1, 2, 3, 4]\nb: *x\nc: *x\nd: *x\n", 10, "f.yaml:4:4: " + bomb_message(10)),
        ("a: &x {p: 1, q: 2}\nb: *x\n", 5, None),  # the mapping, its keys and values
        ("a: &x {p: 1, q: 2}\nb: *x\n", 4, "f.yaml:2:4: " + bomb_message(4)),
        ("a: &x k\n*x : 1\nb: *x\n", 2, None),  # an alias key counts too
        ("a: &x k\n*x : 1\nb: *x\n", 1, "f.yaml:3:4: " + bomb_message(1)),
        ("a: &x [[1, 2], [3]]\nb: *x\n", 6, None),  # nested: 1 + (1 + 2) + (1 + 1)
        ("a: &x [[1, 2], [3]]\nb: *x\n", 5, "f.yaml:2:4: " + bomb_message(5)),
        ("a: &y [1, 2]\nb: &x [*y, *y]\nc: *x\n", 13, None),  # 3 + 3 for b's aliases, 1 + 3 + 3 for c
        ("a: &y [1, 2]\nb: &x [*y, *y]\nc: *x\n", 12, "f.yaml:3:4: " + bomb_message(12)),
    ],
)
def test_the_values_aliases_add_are_counted_against_the_limit(monkeypatch, text, limit, expected):
    monkeypatch.setattr(yamlio, "MAX_ALIAS_NODES", limit)
    if expected is None:
        assert load_yaml(text, "f.yaml")[0] is not None
    else:
        assert message(text) == expected


def test_an_alias_may_expand_to_exactly_the_depth_limit():
    # b's 33 brackets put the alias at depth 34; x's 30 levels and its scalar reach depth 64
    text = "a: &x " + "[" * 30 + "1" + "]" * 30 + "\nb: " + "[" * 33 + "*x" + "]" * 33 + "\n"
    data, _ = load_yaml(text, "f.yaml")
    inner = data["b"]
    for _ in range(33 + 29):
        (inner,) = inner
    assert inner == [1]
    deeper = text.replace("[" * 30 + "1" + "]" * 30, "[" * 31 + "1" + "]" * 31)
    assert message(deeper) == (
        "f.yaml:2:37: nested more than 64 levels deep once aliases are expanded (the limit, yamlio.MAX_DEPTH)"
    )
