"""Load -> edit -> save keeps the file: every comment (the [P]/[G]/[D] provenance notes), the key
order and the layout; only the edited lines change, and the saved file is the edited graph."""

import difflib
import re
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from cpgflow.runtime import Graph
from cpgflow.runtime.errors import GraphError, ParameterError
from cpgflow.runtime.plugins import graph_dirs
from cpgflow.runtime.roundtrip import CommentsLostWarning
from cpgflow.runtime.yamlio import load_yaml

SHIPPED = graph_dirs()[0]
FILES = sorted(SHIPPED.glob("*.yaml"))
_QUOTED = re.compile(r"\"(?:[^\"\\]|\\.)*\"|'[^']*'")


def comments(text: str) -> list[str]:
    """The comment of every line that has one (quoted strings may hold a '#')."""
    found = []
    for line in text.splitlines():
        m = re.search(r"(?:^|\s)(#.*)$", _QUOTED.sub(lambda q: "_" * len(q.group()), line))
        if m:
            found.append(line[m.start(1) :].rstrip())
    return found


def changed_lines(a: str, b: str) -> tuple[list[str], list[str]]:
    """The lines of ``a`` that ``b`` removes, and the lines ``b`` adds."""
    diff = list(difflib.unified_diff(a.splitlines(), b.splitlines(), lineterm="", n=0))
    gone = [line[1:] for line in diff if line.startswith("-") and not line.startswith("---")]
    new = [line[1:] for line in diff if line.startswith("+") and not line.startswith("+++")]
    return gone, new


def save_quietly(g: Graph, path: Path) -> str:
    with warnings.catch_warnings():
        warnings.simplefilter("error", CommentsLostWarning)
        g.save(path)
    return path.read_text()


def params_to_edit(g: Graph, kind: type, prefix: str = "", own=None):
    """Parameters of type ``kind`` to edit, in file order, as ('block.param', value, set in this
    file): those the file of ``g`` sets, then those the files of its subgraphs set (an override),
    then those its blocks leave at their defaults. ``own``: the blocks the file itself writes (a
    variant's others come from its base file: an edit of one is an override, not that line)."""
    for name, node in g.nodes.items():
        for param, value in node.params.items():
            if type(value) is kind or (type(value) is list and value and type(value[0]) is kind):
                yield prefix + f"{name}.{param}", value, not prefix and (own is None or name in own)
    for name, node in g.nodes.items():
        if node.is_subgraph:
            for target, value, _ in params_to_edit(node.subgraph, kind, prefix + name + "."):
                yield target, value, False
    for name, node in g.nodes.items():
        if not node.is_subgraph:
            for param, f in node.block_class().Params.model_fields.items():
                if type(f.default) is kind:
                    yield prefix + f"{name}.{param}", f.default, False


def bumped(value: Any) -> Any:
    """A float one ulp up (the saved text must carry every bit), an int one up, a list with its
    first element so."""
    if isinstance(value, list):
        return [bumped(value[0]), *value[1:]]
    return float(np.nextafter(value, np.inf)) if isinstance(value, float) else value + 1


def edit_a_param(g: Graph, own=None) -> tuple[str, Any, Any, bool]:
    for target, old, in_this_file in [*params_to_edit(g, float, own=own), *params_to_edit(g, int, own=own)]:
        try:
            g.set_param(target, bumped(old))
        except ParameterError:
            continue
        return target, old, bumped(old), in_this_file
    raise AssertionError(f"{g.label}: no parameter to edit")


def assert_same_key_order(before: dict, after: dict):
    assert list(after) == list(before)
    assert [b for b in after["blocks"] if b in before["blocks"]] == list(before["blocks"])
    for name, entry in before["blocks"].items():
        assert [k for k in after["blocks"][name] if k in entry] == list(entry), name


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_editing_a_parameter_of_a_shipped_graph_changes_that_line_and_nothing_else(path, tmp_path):
    text = path.read_text()
    g = Graph.load(path)
    target, old, new, in_this_file = edit_a_param(g, own=set(load_yaml(text, "a")[0].get("blocks") or {}))
    saved = save_quietly(g, tmp_path / path.name)

    assert set(comments(text)) <= set(comments(saved))
    assert len(comments(saved)) == len(comments(text))
    gone, added = changed_lines(text, saved)
    if in_this_file:  # the value's own line, with the value changed and nothing else
        assert len(gone) == len(added) == 1, (gone, added)
        was, now = (re.split(r"[\s,{}\[\]]+", line) for line in (gone[0], added[0]))
        differ = [(a, b) for a, b in zip(was, now) if a != b]
        assert len(was) == len(now) and len(differ) == 1, (gone, added)
        first = (old[0], new[0]) if isinstance(old, list) else (old, new)
        assert (load_yaml(differ[0][0], "a")[0], load_yaml(differ[0][1], "b")[0]) == first
    else:  # added: a parameter left at its default, or an override of a subgraph's member
        assert not gone and added, (gone, added)
    before, after = load_yaml(text, "a")[0], load_yaml(saved, "b")[0]
    assert_same_key_order(before, after)

    again = Graph.load(tmp_path / path.name)
    again.validate()
    assert again.to_dict() == g.to_dict()
    top, _, rest = target.partition(".")
    assert again.nodes[top].params[rest] == new


def test_the_controller_keeps_all_its_comments_through_an_override_of_a_member(tmp_path):
    """The case of the issue: amos_wd06.yaml lost every comment on an edit and save."""
    text = (SHIPPED / "amos_wd06.yaml").read_text()
    g = Graph.load("amos_wd06.yaml")
    g.set_param("pre.light_L.threshold", 0.08)
    saved = save_quietly(g, tmp_path / "edited.yaml")
    assert (len(text.splitlines()), len(comments(text))) == (84, 35)
    assert (len(saved.splitlines()), len(comments(saved))) == (85, 35)
    assert comments(saved) == comments(text)
    gone, added = changed_lines(text, saved)
    assert (gone, added) == ([], ["    params: {light_L.threshold: 0.08}"])
    assert (
        saved.index("graph: preprocessing.yaml")
        < saved.index("light_L.threshold")
        < saved.index('{"*": inputs, m: m_last.y}   # every sensor it reads, by name; its own commands')
    )
    again = Graph.load(tmp_path / "edited.yaml")
    assert again.nodes["pre"].params == {"light_L.threshold": 0.08}
    assert again.to_dict() == g.to_dict()


def test_an_edit_inside_a_wrapped_flow_mapping_keeps_its_wrapping_and_comments(tmp_path):
    text = (SHIPPED / "amos_wd06_closed_loop.yaml").read_text()
    g = Graph.load("amos_wd06_closed_loop.yaml")
    g.set_param("robot.noise", {**g.nodes["robot"].params["noise"], "GR": 0.03})
    saved = save_quietly(g, tmp_path / "loop.yaml")
    gone, added = changed_lines(text, saved)
    assert len(gone) == len(added) == 1 and gone[0].replace("GR: 0.02", "GR: 0.03") == added[0]
    assert comments(saved) == comments(text)
    assert Graph.load(tmp_path / "loop.yaml").to_dict() == g.to_dict()


def test_removing_a_block_removes_its_entry_and_its_wires(tmp_path):
    text = (SHIPPED / "amos_wd06.yaml").read_text()
    g = Graph.load("amos_wd06.yaml").remove("orient")
    saved = save_quietly(g, tmp_path / "no_orient.yaml")
    gone, added = changed_lines(text, saved)
    assert gone[:3] == [
        "  orient:",
        "    graph: orienting.yaml",
        '    inputs: {"*": inputs, ahead: pre.ir_ahead}   '
        "# IR1..IR4, LDR1, LDR2 by name; ahead: not at the ground",
    ]
    assert added == ["    inputs: {c_A: post.post1, c_B: post.post2}", "         reflex.m]"]
    gone_comment = "# IR1..IR4, LDR1, LDR2 by name; ahead: not at the ground"
    assert set(comments(text)) - set(comments(saved)) == {gone_comment}
    data = load_yaml(saved, "x")[0]
    assert "orient" not in data["blocks"] and list(data["blocks"]) == [
        b for b in load_yaml(text, "y")[0]["blocks"] if b != "orient"
    ]
    assert Graph.load(tmp_path / "no_orient.yaml").to_dict() == g.to_dict()


def test_removing_a_block_keeps_the_comment_lines_around_it(tmp_path):
    """The group comment above fc1 ... fc6 and the one below stay: they are not fc1's."""
    text = (SHIPPED / "preprocessing.yaml").read_text()
    g = Graph.load("preprocessing.yaml").remove("fc1")
    saved = save_quietly(g, tmp_path / "pre.yaml")
    assert comments(saved) == comments(text)
    gone, _ = changed_lines(text, saved)
    assert gone[0] == "  fc1: {type: HysteresisNeuron, inputs: {s: fc1_s.y}}"
    assert Graph.load(tmp_path / "pre.yaml").to_dict() == g.to_dict()


def test_adding_a_block_appends_it_in_the_style_of_its_neighbours(tmp_path):
    sensors = Graph.load("sensor_interface.yaml").add("extra", "Gain", {"k": 1.5}, inputs={"u": "pitch.y"})
    saved = save_quietly(sensors, tmp_path / "sensors.yaml")
    gone, added = changed_lines((SHIPPED / "sensor_interface.yaml").read_text(), saved)
    assert gone == [] and added == ["  extra: {type: Gain, params: {k: 1.5}, inputs: {u: pitch.y}}"]
    assert saved.endswith(added[0] + "\n")

    pre = Graph.load("preprocessing.yaml").add("extra", "Gain", {"k": 1.5}, inputs={"u": "gyro.y"})
    saved = save_quietly(pre, tmp_path / "pre.yaml")
    gone, added = changed_lines((SHIPPED / "preprocessing.yaml").read_text(), saved)
    assert gone == []
    assert added == ["  extra:", "    type: Gain", "    params: {k: 1.5}", "    inputs: {u: gyro.y}"]
    assert saved.index("    inputs: {x: inputs.UD}\n  extra:\n") < saved.index("# the detector flags")

    top = Graph.load("amos_wd06.yaml").add("extra", "Gain", {"k": 1.5}, inputs={"u": "cpg.x1"})
    top.probe("extra.y")
    text = (SHIPPED / "amos_wd06.yaml").read_text()
    saved = save_quietly(top, tmp_path / "top.yaml")
    gone, added = changed_lines(text, saved)
    assert added == [
        "  extra:",
        "    type: Gain",
        "    params: {k: 1.5}",
        "    inputs: {u: cpg.x1}",
        "         orient.u_L, orient.u_R, reflex.m, extra.y]",
    ]
    assert gone == ["         orient.u_L, orient.u_R, reflex.m]"]
    assert list(load_yaml(saved, "x")[0]["blocks"])[-1] == "extra"
    assert Graph.load(tmp_path / "top.yaml").to_dict() == top.to_dict()


def test_a_variant_is_saved_as_a_variant(tmp_path):
    """An edit of a block the base gives copies the block into the variant; a removed base block
    goes into 'remove:'; the variant's comments and 'extends:' stay."""
    text = (SHIPPED / "amos_wd06_learning.yaml").read_text()
    g = Graph.load("amos_wd06_learning.yaml")
    g.set_param("pre.light_L.threshold", 0.08)
    g.remove("cpg")  # and with it the base's probes cpg.mu, cpg.x1, ...: a variant cannot say that
    with pytest.warns(CommentsLostWarning, match="cannot remove or reorder the probes of its base"):
        g.save(tmp_path / "flat.yaml")
    assert Graph.load(tmp_path / "flat.yaml").to_dict() == g.to_dict()  # the plain dump, still right

    g = Graph.load("amos_wd06_learning.yaml")
    g.set_param("pre.light_L.threshold", 0.08)
    g.remove("pre")  # its wires go too: reflex (a base block) reads pre.upside_down
    saved = save_quietly(g, tmp_path / "variant.yaml")
    data = load_yaml(saved, "x")[0]
    assert data["extends"] == "amos_wd06.yaml" and data["remove"] == ["pre"]
    assert data["blocks"]["reflex"] == {"graph": "reflex.yaml", "inputs": {"m": "motor.m"}}
    assert set(comments(text)) <= set(comments(saved))
    assert Graph.load(tmp_path / "variant.yaml").to_dict() == g.to_dict()

    g = Graph.load("amos_wd06_learning.yaml")
    g.set_param("pre.light_L.threshold", 0.08)
    saved = save_quietly(g, tmp_path / "override.yaml")
    assert load_yaml(saved, "x")[0]["blocks"]["pre"]["params"] == {"light_L.threshold": 0.08}
    assert comments(saved) == comments(text)
    assert Graph.load(tmp_path / "override.yaml").to_dict() == g.to_dict()


def test_floats_survive_a_round_trip_edit_to_the_last_bit(tmp_path):
    awkward = [0.1 + 0.2, 1 / 3, float(np.nextafter(1.0, 2.0)), 1e-300, 5e-324, 1.7976931348623157e308]
    g = Graph.load("preprocessing.yaml")
    g.set_param("light_L.threshold", 2 / 3)
    g.set_param("rearing.weights", awkward[:2])
    g.set_param("light.weights", awkward[2:4])
    g.set_param("strong_light.weights", awkward[4:])
    g.set_param("light_R.release", -1e22)
    g.dt = 1 / 27
    save_quietly(g, tmp_path / "bits.yaml")
    again = Graph.load(tmp_path / "bits.yaml")
    assert again.nodes["light_L"].params["threshold"] == 2 / 3
    sums = ("rearing", "light", "strong_light")
    assert [w for n in sums for w in again.nodes[n].params["weights"]] == awkward
    assert again.nodes["light_R"].params["release"] == -1e22
    assert again.dt == 1 / 27 and again.to_dict() == g.to_dict()


def test_saving_over_a_file_changed_on_disk_since_loading_is_an_error(tmp_path):
    path = tmp_path / "cpg.yaml"
    path.write_text((SHIPPED / "cpg.yaml").read_text())
    g = Graph.load(path)
    g.set_param("cpg.lam", 0.06)
    g.save(path)  # unchanged on disk since it was loaded: fine, and again after that save
    g.set_param("cpg.lam", 0.07)
    g.save(path)
    assert "lam: 0.07" in path.read_text() and "# every parameter is ChaosCPG's default" in path.read_text()

    someone_else = path.read_text().replace("lam: 0.07", "lam: 0.08")
    path.write_text(someone_else)
    with pytest.raises(GraphError, match="changed on disk since it was loaded"):
        g.save(path)
    assert path.read_text() == someone_else
    g.save(tmp_path / "mine.yaml")  # elsewhere: the text that was loaded, with the edits
    assert Graph.load(tmp_path / "mine.yaml").nodes["cpg"].params["lam"] == 0.07


def test_a_graph_from_a_string_keeps_its_comments_and_one_built_in_code_saves_as_before(tmp_path):
    text = "name: s  # the name\nblocks:\n  # a gain\n  k: {type: Gain, params: {k: 2.0}}  # doubles\n"
    g = Graph.from_yaml(text)
    g.set_param("k.k", 3.0)
    assert save_quietly(g, tmp_path / "s.yaml") == text.replace("k: 2.0", "k: 3.0")

    built = Graph(name="b").add("k", "Gain", {"k": 2.0})
    save_quietly(built, tmp_path / "b.yaml")
    assert (tmp_path / "b.yaml").read_text() == built.to_yaml()


def test_saving_into_a_new_folder_keeps_the_comments(tmp_path):
    from conftest import GRAPHS

    g = Graph.load(GRAPHS / "valid" / "composed.yaml")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a CommentsLostWarning would fail the test
        g.save(tmp_path / "new" / "folder" / "composed.yaml")
    saved = (tmp_path / "new" / "folder" / "composed.yaml").read_text()
    original = (GRAPHS / "valid" / "composed.yaml").read_text()
    assert [ln for ln in saved.splitlines() if "#" in ln] == [ln for ln in original.splitlines() if "#" in ln]
