"""Wiring diagrams: every format is written and readable, delays and subgraphs show, layouts hold."""

import ast
import json
import re
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib.image
import networkx as nx
import pytest

import cpgflow.runtime.draw
from cpgflow.runtime import Graph, GraphError
from cpgflow.runtime.cli import main
from cpgflow.runtime.draw import DELAY_MARK, draw, to_dot, to_html, to_mermaid, to_svg
from cpgflow.runtime.draw.style import MEANING

SVG = "{http://www.w3.org/2000/svg}"

INNER = """
name: inner
inputs: {x: {}}
outputs: {y: g.y}
blocks:
  g: {type: Gain, params: {k: 0.5}, inputs: {u: inputs.x}}
"""

POST = """
name: post
inputs: {x: {}, bias: {default: 0.25}}
outputs: {y: inner.y}
blocks:
  add: {type: Sum, params: {n: 2}, inputs: {in0: inputs.x, in1: inputs.bias}}
  neuron: {type: TanhNeuron, inputs: {x: add.y}}
  inner: {graph: inner.yaml, inputs: {x: neuron.y}}
"""

# a feedback loop closed by a UnitDelay, a nested subgraph, a slow block, a graph input and output
LOOP = """
name: loop
inputs: {ext: {}}
outputs: {out: post.y}
blocks:
  drive: {type: Constant, params: {value: 0.5}}
  sum: {type: Sum, params: {n: 2}, inputs: {in0: drive.y, in1: delay.y}}
  gain: {type: Gain, params: {k: 0.9}, inputs: {u: sum.y}}
  delay: {type: UnitDelay, inputs: {u: gain.y}}
  post: {graph: post.yaml, inputs: {x: gain.y}}
  slow: {type: Gain, rate: 4, inputs: {u: inputs.ext}}
"""

ENGINES = [
    "builtin",
    pytest.param(
        "graphviz",
        marks=pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz dot is not installed"),
    ),
]


@pytest.fixture
def loop(tmp_path):
    (tmp_path / "post.yaml").write_text(POST)
    (tmp_path / "inner.yaml").write_text(INNER)
    return Graph.from_yaml(LOOP, "loop.yaml", base=tmp_path)


def svg_boxes(svg: str, attr: str) -> dict[str, tuple[float, float, float, float]]:
    """The outline (x0, y0, x1, y1) of every SVG group carrying ``attr``, by its value."""
    out = {}
    for g in ET.fromstring(svg).iter(f"{SVG}g"):
        if attr in g.attrib:
            r = g.find(f"{SVG}rect")
            x, y = float(r.get("x")), float(r.get("y"))
            out[g.get(attr)] = (x, y, x + float(r.get("width")), y + float(r.get("height")))
    return out


def svg_wire(svg: str, src: str, dst: str) -> ET.Element:
    for g in ET.fromstring(svg).iter(f"{SVG}g"):
        if g.get("data-from") == src and g.get("data-to") == dst:
            return g
    raise AssertionError(f"no wire {src} -> {dst} in the drawing")


def overlap(a, b) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def inside(a, b) -> bool:
    return b[0] <= a[0] and b[1] <= a[1] and a[2] <= b[2] and a[3] <= b[3]


@pytest.mark.parametrize("engine", ENGINES)
def test_every_format_is_written_and_readable(loop, tmp_path, engine):
    written = {s: draw(loop, tmp_path / f"loop{s}", engine=engine) for s in (".svg", ".png", ".dot", ".mmd")}
    assert all(p == tmp_path / f"loop{s}" for s, p in written.items())

    assert ET.parse(written[".svg"]).getroot().tag == f"{SVG}svg"
    assert written[".png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pixels = matplotlib.image.imread(written[".png"])
    assert pixels.shape[0] > 100 and pixels.shape[1] > 100
    dot = written[".dot"].read_text(encoding="utf-8")
    assert all(f'"{name}"' in dot for name in loop.validate().blocks)
    assert "subgraph cluster_" in dot
    mmd = written[".mmd"].read_text(encoding="utf-8")
    assert mmd.startswith("flowchart") and "subgraph" in mmd


def test_graph_draw_and_jupyter_use_the_same_drawing(loop, tmp_path, monkeypatch):
    monkeypatch.setenv("CPGFLOW_DRAW_ENGINE", "builtin")
    assert loop.draw(tmp_path / "loop.svg").read_text(encoding="utf-8") == loop._repr_svg_()


def test_the_delay_wire_is_dashed_and_marked(loop, tmp_path):
    dot = draw(loop, tmp_path / "loop.dot").read_text(encoding="utf-8")
    feedback = next(line for line in dot.splitlines() if '"delay":o0:e -> "sum":i1:w' in line)
    forward = next(line for line in dot.splitlines() if '"sum":o0:e -> "gain":i0:w' in line)
    assert "style=dashed" in feedback and DELAY_MARK in feedback
    assert "dashed" not in forward

    svg = draw(loop, tmp_path / "loop.svg", engine="builtin").read_text(encoding="utf-8")
    wire = svg_wire(svg, "delay.y", "sum.in1")
    assert "delay" in wire.get("class").split()
    assert wire.find(f"{SVG}path").get("stroke-dasharray")
    assert DELAY_MARK in [t.text for t in wire.iter(f"{SVG}text")]
    assert svg_wire(svg, "sum.y", "gain.u").find(f"{SVG}path").get("stroke-dasharray") is None
    # a neuron's output is its state too: its wires carry the previous tick
    assert svg_wire(svg, "post.neuron.y", "post.inner.g.u").find(f"{SVG}path").get("stroke-dasharray")

    mmd = draw(loop, tmp_path / "loop.mmd").read_text(encoding="utf-8")
    assert any("-.->" in line and DELAY_MARK in line and "y→in1" in line for line in mmd.splitlines())


def test_blocks_show_type_ports_rate_and_constants(loop):
    svg = to_svg(loop, engine="builtin")
    texts = {
        g.get("data-block"): [t.text for t in g.iter(f"{SVG}text")]
        for g in ET.fromstring(svg).iter(f"{SVG}g")
        if g.get("data-block")
    }
    assert texts["sum"] == ["sum", "Sum", "in0", "in1", "y"]
    assert "Gain · every 4 ticks" in texts["slow"]
    # an input left to its default shows the value instead of a wire
    assert "in1=0.25" in texts["post.add"]
    terminals = {g.get("data-terminal") for g in ET.fromstring(svg).iter(f"{SVG}g") if g.get("data-terminal")}
    assert terminals == {"inputs.ext", "outputs.out"}


def test_builtin_layout_nests_clusters_without_overlap(loop):
    svg = to_svg(loop, engine="builtin")
    blocks, clusters = svg_boxes(svg, "data-block"), svg_boxes(svg, "data-cluster")
    assert set(blocks) == set(loop.validate().blocks)
    assert set(clusters) == {"post", "post.inner"}
    assert "post (post)" in svg and "inner (inner)" in svg
    check_layout(loop, svg)


def check_layout(graph: Graph, svg: str) -> None:
    """No two blocks overlap, each sits inside all its clusters, sibling clusters stay apart."""
    flat = graph.validate()
    blocks, clusters = svg_boxes(svg, "data-block"), svg_boxes(svg, "data-cluster")
    names = sorted(blocks)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            assert not overlap(blocks[a], blocks[b]), f"{a} and {b} overlap"
    for name, fb in flat.blocks.items():
        for c in clusters:
            if fb.cluster == c or fb.cluster.startswith(c + "."):
                assert inside(blocks[name], clusters[c]), f"{name} sticks out of cluster {c}"
            else:
                assert not overlap(blocks[name], clusters[c]), f"{name} overlaps cluster {c}"
    for a in clusters:
        for b in clusters:
            nested = b.startswith(a + ".") or a.startswith(b + ".")
            if a < b and not nested:
                assert not overlap(clusters[a], clusters[b]), f"clusters {a} and {b} overlap"


def test_unknown_suffix_names_the_supported_ones(loop, tmp_path):
    with pytest.raises(GraphError) as err:
        draw(loop, tmp_path / "loop.pdf")
    assert all(s in str(err.value) for s in (".svg", ".png", ".dot", ".mmd"))
    assert not (tmp_path / "loop.pdf").exists()


def test_graphviz_engine_without_dot_says_how_to_draw_anyway(loop, tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.setenv("CPGFLOW_DRAW_ENGINE", "graphviz")
    with pytest.raises(GraphError, match="builtin"):
        loop.draw(tmp_path / "loop.svg")
    monkeypatch.delenv("CPGFLOW_DRAW_ENGINE")
    assert ET.parse(loop.draw(tmp_path / "loop.svg")).getroot().tag == f"{SVG}svg"  # auto falls back


def test_same_graph_gives_the_same_bytes(tmp_path):
    (tmp_path / "post.yaml").write_text(POST)
    (tmp_path / "inner.yaml").write_text(INNER)
    for suffix in (".svg", ".png", ".dot", ".mmd", ".html"):
        first, second = (
            draw(
                Graph.from_yaml(LOOP, "loop.yaml", base=tmp_path), tmp_path / f"{n}{suffix}", engine="builtin"
            ).read_bytes()
            for n in "ab"
        )
        assert first == second, suffix


LEG = """
name: leg
inputs: {c1: {}, c2: {}, fc: {}}
outputs: {tc: tc.y, fti: fti.y}
blocks:
  d1: {type: UnitDelay, inputs: {u: inputs.c1}}
  d2: {type: UnitDelay, inputs: {u: d1.y}}
  d3: {type: UnitDelay, inputs: {u: d2.y}}
  mix: {type: Sum, params: {n: 2}, inputs: {in0: d3.y, in1: inputs.fc}}
  tc: {type: TanhNeuron, inputs: {x: mix.y}}
  ctr: {type: TanhNeuron, inputs: {x: inputs.c2}}
  gain: {type: Gain, params: {k: 0.5}, inputs: {u: ctr.y}}
  fti: {type: TanhNeuron, inputs: {x: gain.y}}
"""

CPG = """
name: cpg
inputs: {mod: {}}
outputs: {o1: h1.y, o2: h2.y}
blocks:
  s1: {type: Sum, params: {n: 3, weights: [1.4, 0.4, 1]}, inputs: {in0: h1.y, in1: h2.y, in2: inputs.mod}}
  s2: {type: Sum, params: {n: 2, weights: [1.4, -0.4]}, inputs: {in0: h2.y, in1: h1.y}}
  h1: {type: TanhNeuron, inputs: {x: s1.y}}
  h2: {type: TanhNeuron, inputs: {x: s2.y}}
"""


def controller(tmp_path) -> Graph:
    """A graph the size of the hexapod controller: a CPG, six legs, sensor feedback."""
    (tmp_path / "leg.yaml").write_text(LEG)
    (tmp_path / "cpg.yaml").write_text(CPG)
    legs = "\n".join(
        f"  L{i}: {{graph: leg.yaml, inputs: {{c1: cpg.o{1 + i % 2}, c2: cpg.o{2 - i % 2}, "
        f"fc: inputs.FC{i}}}}}"
        for i in range(1, 7)
    )
    text = (
        f"name: controller\ninputs: {{{', '.join(f'FC{i}: {{}}' for i in range(1, 7))}}}\n"
        f"outputs: {{{', '.join(f'TC{i}: L{i}.tc' for i in range(1, 7))}}}\nblocks:\n"
        "  drive: {type: Constant, params: {value: 0.04}}\n"
        "  fb: {type: Gain, params: {k: 0.1}, inputs: {u: L6.fti}}\n"
        "  mod: {type: Sum, params: {n: 2}, inputs: {in0: drive.y, in1: fb.y}}\n"
        "  cpg: {graph: cpg.yaml, inputs: {mod: mod.y}}\n" + legs + "\n"
    )
    return Graph.from_yaml(text, "controller.yaml", base=tmp_path)


def test_a_controller_sized_graph_is_laid_out_cleanly(tmp_path):
    g = controller(tmp_path)
    assert len(g.validate().blocks) >= 50
    check_layout(g, to_svg(g, engine="builtin"))
    png = draw(g, tmp_path / "controller.png", engine="builtin")
    assert matplotlib.image.imread(png).shape[1] > 1000


def test_the_drawing_imports_neither_graph_nor_scheduler_and_no_module_circles():
    """The drawing takes a Graph and calls its validate(): graph.py imports the drawing (lazily),
    so the drawing importing graph or scheduler back would close a circle."""
    folder = Path(cpgflow.runtime.draw.__file__).parent
    siblings: nx.DiGraph = nx.DiGraph()
    for file in sorted(folder.glob("*.py")):
        module = file.stem
        siblings.add_node(module)
        tree = ast.parse(file.read_text(encoding="utf-8"))
        typing_only = {
            id(n)
            for node in ast.walk(tree)
            if isinstance(node, ast.If) and ast.unparse(node.test) == "TYPE_CHECKING"
            for n in ast.walk(node)
        }
        for node in ast.walk(tree):
            if id(node) in typing_only or not isinstance(node, (ast.Import, ast.ImportFrom)):
                continue
            line = f"{file.name}: {ast.unparse(node)}"
            if isinstance(node, ast.Import):
                assert not any(a.name.startswith("cpgflow") for a in node.names), line
                continue
            assert node.level > 0 or not (node.module or "").startswith("cpgflow"), line
            used = [node.module.split(".")[0]] if node.module else [a.name for a in node.names]
            if node.level == 2:
                assert not {"graph", "scheduler"} & set(used), line
            elif node.level == 1:
                siblings.add_edges_from((module, u) for u in used)
    assert nx.is_directed_acyclic_graph(siblings), list(nx.simple_cycles(siblings))


# ----- --depth: a subgraph drawn as one box ------------------------------------------------------
def groups(svg: str, attr: str) -> dict[str, ET.Element]:
    return {g.get(attr): g for g in ET.fromstring(svg).iter(f"{SVG}g") if g.get(attr) is not None}


def texts(g: ET.Element) -> list[str]:
    return [t.text for t in g.iter(f"{SVG}text")]


def test_depth_1_draws_each_subgraph_as_one_box_with_its_ports(loop):
    svg = to_svg(loop, engine="builtin", depth=1)
    assert set(groups(svg, "data-block")) == {"drive", "sum", "gain", "delay", "slow"}
    assert set(groups(svg, "data-subgraph")) == {"post"} and not groups(svg, "data-cluster")
    # its ports are the subgraph file's inputs and outputs; an input left to its default is a constant
    assert texts(groups(svg, "data-subgraph")["post"]) == ["post", "post", "x", "bias=0.25", "y"]
    assert svg_wire(svg, "gain.y", "post.x").find(f"{SVG}path").get("stroke-dasharray") is None
    assert svg_wire(svg, "post.y", "outputs.out") is not None
    assert svg_wire(svg, "delay.y", "sum.in1").find(f"{SVG}path").get("stroke-dasharray")
    blocks = svg_boxes(svg, "data-block") | svg_boxes(svg, "data-subgraph")
    for a in blocks:
        assert not any(overlap(blocks[a], blocks[b]) for b in blocks if b != a), a


def test_depth_2_opens_the_top_subgraphs_and_closes_the_ones_inside(loop):
    svg = to_svg(loop, engine="builtin", depth=2)
    assert set(groups(svg, "data-cluster")) == {"post"}
    assert set(groups(svg, "data-subgraph")) == {"post.inner"}
    assert {"post.add", "post.neuron"} <= set(groups(svg, "data-block"))
    assert "post.inner.g" not in groups(svg, "data-block")
    assert svg_wire(svg, "post.neuron.y", "post.inner.x").find(f"{SVG}path").get("stroke-dasharray")
    assert svg_wire(svg, "post.inner.y", "outputs.out") is not None
    # deep enough: the same drawing as no depth at all
    assert to_svg(loop, engine="builtin", depth=3) == to_svg(loop, engine="builtin")


def test_depth_closes_subgraphs_in_dot_and_mermaid(loop):
    dot = to_dot(loop, depth=1)
    assert '"post" [label=<' in dot and '"post.add"' not in dot and "subgraph cluster_" not in dot
    assert '"gain":o0:e -> "post":i0:w;' in dot
    assert '"post":o0:e -> "output:out":i0:w;' in dot
    mmd = to_mermaid(loop, depth=1)
    assert "<b>post</b><br/>post" in mmd and "add" not in mmd and "classDef subgraph" in mmd


@pytest.mark.parametrize("engine", ENGINES)
def test_every_engine_draws_the_closed_subgraph(loop, engine):
    svg = to_svg(loop, engine=engine, depth=1)
    assert "bias=0.25" in svg and "inner (inner)" not in svg and "neuron" not in svg


def test_a_wire_reaching_inside_a_closed_subgraph_leaves_by_a_port_named_by_its_path(tmp_path):
    (tmp_path / "post.yaml").write_text(POST)
    (tmp_path / "inner.yaml").write_text(INNER)
    tapped = LOOP + "  tap: {type: Gain, inputs: {u: post.neuron.y}}\n"
    g = Graph.from_yaml(tapped, "loop.yaml", base=tmp_path)
    svg = to_svg(g, engine="builtin", depth=1)
    assert texts(groups(svg, "data-subgraph")["post"])[-2:] == ["y", "neuron.y"]
    assert svg_wire(svg, "post.neuron.y", "tap.u").find(f"{SVG}path").get("stroke-dasharray")


def test_the_cli_draws_to_a_depth_and_refuses_depth_0(loop, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("CPGFLOW_DRAW_ENGINE", "builtin")
    (tmp_path / "loop.yaml").write_text(LOOP)
    out = tmp_path / "closed.svg"
    assert main(["draw", str(tmp_path / "loop.yaml"), "-o", str(out), "--depth", "1"]) == 0
    assert set(groups(out.read_text(encoding="utf-8"), "data-subgraph")) == {"post"}
    assert main(["draw", str(tmp_path / "loop.yaml"), "-o", str(tmp_path / "v.html")]) == 0
    assert (tmp_path / "v.html").read_text(encoding="utf-8") == to_html(Graph.load(tmp_path / "loop.yaml"))
    capsys.readouterr()
    assert main(["draw", str(tmp_path / "loop.yaml"), "-o", str(out), "--depth", "0"]) == 2
    assert "--depth 0: expected an integer >= 1" in capsys.readouterr().err
    assert main(["draw", "--help"]) == 0
    assert "--depth N             draw N levels (1: the graph's own blocks" in capsys.readouterr().out
    assert main(["--help"]) == 0
    assert (
        " ".join(capsys.readouterr().out.split()).count("(.svg .png .dot .mmd, .html an interactive viewer)")
        == 1
    )


# ----- legends -------------------------------------------------------------------------------------
def test_every_format_has_a_legend_of_the_marks_it_uses(loop, tmp_path):
    used = ["neuron", "delay", "", "cluster", "terminal", "const", "wire", "delay wire"]
    svg = to_svg(loop, engine="builtin")
    key = groups(svg, "data-legend")[""]
    assert texts(key) == [
        "Legend",
        *[t for k in used for t in (["x=1"] if k == "const" else []) + [MEANING[k]]],
    ]
    # the legend sits below the diagram, inside the picture
    top = min(float(t.get("y")) for t in key.iter(f"{SVG}text"))
    assert (
        max(b[3] for b in svg_boxes(svg, "data-block").values())
        < top
        < float(ET.fromstring(svg).get("height"))
    )
    dot, mmd = to_dot(loop), to_mermaid(loop)
    for text in (dot, mmd):
        assert all(MEANING[k].split(" (")[0] in text for k in used), text
    assert 'subgraph legend["Legend"]' in mmd and '-.->|"z⁻¹ value of the previous tick' in mmd
    assert "Legend" in dot
    closed = to_svg(loop, engine="builtin", depth=1)
    assert MEANING["subgraph"] in texts(groups(closed, "data-legend")[""])
    assert MEANING["cluster"] not in texts(groups(closed, "data-legend")[""])


def test_a_legend_lists_only_the_marks_in_the_picture(tmp_path):
    plain = Graph.from_yaml(
        "name: plain\ninputs: {x: {}}\noutputs: {y: g.y}\nblocks:\n  g: {type: Gain, inputs: {u: inputs.x}}\n"
    )
    key = texts(groups(to_svg(plain, engine="builtin"), "data-legend")[""])
    assert key == ["Legend", MEANING[""], MEANING["terminal"], MEANING["wire"]]
    mmd = to_mermaid(plain)
    assert "-.->" not in mmd and MEANING["delay wire"] not in mmd and "graph input, output" in mmd
    png = draw(plain, tmp_path / "plain.png", engine="builtin")
    assert matplotlib.image.imread(png).shape[0] > 100  # the legend's rows below two boxes


# ----- the viewer's page ---------------------------------------------------------------------------
VIEWED = """
name: viewed
inputs: {x: {}}
outputs: {y: post.y}
blocks:
  # [P] the gain of the paper's Fig. 1
  # (a second line)
  gain:
    type: Gain
    params:
      k: 0.9    # [D] a value of ours
    inputs: {u: inputs.x}
  post: {graph: post.yaml, inputs: {x: gain.y}, params: {neuron.w: 2.0}}  # [G] the post-processing
"""


def viewer_data(page: str) -> dict:
    found = re.search(r'<script type="application/json" id="cpgflow-data">(.*?)</script>', page, re.S)
    return json.loads(found.group(1))


def test_the_viewer_page_needs_no_network(loop):
    page = to_html(loop)
    links = re.findall(r"""\b(?:src|href)\s*=\s*["']([^"']*)""", page)
    assert links == ["data:,"]  # the icon: none, so the browser asks for no favicon
    assert not re.findall(r"@import|url\(|fetch\(|XMLHttpRequest", page)
    assert set(re.findall(r"https?://[^\s\"'<>)]+", page)) == {"http://www.w3.org/2000/svg"}
    assert page.count("<script") == 2  # the data and the viewer, both inline


def test_the_viewer_shows_each_blocks_ports_parameters_and_the_files_comments(tmp_path, monkeypatch):
    (tmp_path / "post.yaml").write_text(POST)
    (tmp_path / "inner.yaml").write_text(INNER)
    (tmp_path / "viewed.yaml").write_text(VIEWED)
    monkeypatch.chdir(tmp_path)
    data = viewer_data(to_html(Graph.load("viewed.yaml"), depth=1))
    assert data["depth"] == 1 and data["title"] == "viewed"
    boxes = {b["id"]: b for b in data["boxes"]}
    gain = boxes["gain"]["info"]
    assert gain["type"] == "Gain (cpgflow.blocks.arithmetic)"
    assert gain["where"] == "viewed.yaml:8:3"
    assert gain["comment"] == "[P] the gain of the paper's Fig. 1\n(a second line)"
    params = {p["name"]: p for p in gain["params"]}
    assert params["k"] == {
        "name": "k",
        "value": "0.9",
        "where": "viewed.yaml:11:7",
        "comment": "[D] a value of ours",
        "doc": "gain",
    }
    assert params["shape"]["where"] == "default" and params["shape"]["doc"]  # the field's description
    assert gain["ports"]["in"] == [
        {"name": "u", "dtype": "float64", "shape": [], "doc": "input", "from": "inputs.x"}
    ]
    assert gain["ports"]["out"][0]["name"] == "y" and gain["doc"]
    neuron = {p["name"]: p for p in boxes["post.neuron"]["info"]["params"]}
    # set by the including file's override, not where the block is written
    assert neuron["w"]["where"] == "viewed.yaml:13:58" and neuron["w"]["value"] == "2.0"
    assert neuron["w"]["comment"] == "[G] the post-processing"
    assert neuron["b"]["where"] == "default" and neuron["b"]["comment"] == ""
    assert boxes["post.neuron"]["info"]["ports"]["out"][0]["state"]
    post = {c["id"]: c for c in data["clusters"]}["post"]
    assert post["info"]["comment"] == "[G] the post-processing"
    assert post["info"]["type"] == "subgraph post, 3 blocks"
    assert post["info"]["file"].endswith("post.yaml") and post["info"]["where"] == "viewed.yaml:13:3"
    assert [p["name"] for p in post["info"]["ports"]["in"]] == ["x", "bias"]
    assert post["info"]["ports"]["in"][0]["from"] == "gain.y"
    assert post["box"]["ins"] == [["x", "x", False], ["bias", "bias=0.25", True]]
    assert post["feeds"][0] == ["gain", 0, False] and post["feeds"][1] is None
    assert post["exits"] == {"post.inner.g#0": 0}
    assert post["info"]["ports"]["out"] == [{"name": "y", "dtype": "float64", "shape": [], "doc": "k·u"}]


# ----- the shipped diagrams --------------------------------------------------------------------
ROOT = Path(__file__).parents[2]
#: every diagram in docs/: its graph, depth and engine, and the command that makes it
SHIPPED = {
    "docs/wiring.svg": ("graphs/amos_wd06.yaml", 1, "builtin"),
    "docs/wiring.html": ("graphs/amos_wd06.yaml", 1, None),
}


def test_every_diagram_in_docs_is_listed():
    listed = {Path(p).name for p in SHIPPED}
    drawn = {p.name for s in (".svg", ".html") for p in (ROOT / "docs").glob(f"wiring*{s}")}
    assert drawn == listed


@pytest.mark.parametrize("shipped", sorted(SHIPPED))
def test_a_shipped_diagram_is_up_to_date_with_its_graph(shipped, tmp_path, monkeypatch):
    graph, depth, engine = SHIPPED[shipped]
    monkeypatch.chdir(ROOT)  # the page names graph files as the command line did
    fresh = draw(Graph.load(graph), tmp_path / Path(shipped).name, engine=engine, depth=depth)
    env = f"CPGFLOW_DRAW_ENGINE={engine} " if engine else ""
    assert fresh.read_bytes() == (ROOT / shipped).read_bytes(), (
        f"{shipped} is out of date with {graph}: run `{env}cpgflow draw {graph} --depth {depth} -o {shipped}`"
    )
