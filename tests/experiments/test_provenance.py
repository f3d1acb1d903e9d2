"""A run folder says what was run (summary.json's provenance: the command line, every --set, the
seed, the world, a copy of the graph's YAML files, the versions), and ``cpgflow run --from``
repeats the run from it alone, bit for bit."""

from __future__ import annotations

import hashlib
import json
import platform
import shutil
from importlib.metadata import version
from pathlib import Path

import numpy as np
import pytest

from cpgflow.experiments.closed_loop import paths as P
from cpgflow.experiments.provenance import graph_files
from cpgflow.robots.worlds import WORLDS_DIR
from cpgflow.runtime import Graph
from cpgflow.runtime.cli import main

SECONDS = "2"
SETS = ["controller.gait.selector.force=4", "robot.noise={FC1: 0.3, GR: 0.01}"]


def run_args(out: Path, world: Path) -> list[str]:
    sets = [w for s in SETS for w in ("--set", s)]
    return ["run", "--seconds", SECONDS, "--seed", "7", "--world", str(world), *sets, "--out", str(out), "-q"]


def arrays(folder: Path) -> dict[str, np.ndarray]:
    with np.load(folder / "recording.npz") as z:
        return {k: z[k] for k in z.files}


def summary(folder: Path) -> dict:
    """The folder's summary.json, read as strict JSON (no NaN, no Infinity)."""
    return json.loads((folder / "summary.json").read_text(), parse_constant=lambda c: pytest.fail(c))


@pytest.fixture(scope="module")
def first(tmp_path_factory) -> tuple[Path, list[str]]:
    """A 2 s run in a world file of the user's own (deleted after the run: the folder alone must
    repeat it), with two --set, seed 7."""
    root = tmp_path_factory.mktemp("prov")
    world = root / "my_world.yaml"
    world.write_text((WORLDS_DIR / "obstacles.yaml").read_text())
    argv = run_args(root / "run", world)
    assert main(argv) == 0
    world.unlink()
    return root / "run", argv


@pytest.mark.slow
def test_summary_records_command_sets_seed_world_graph_and_versions(first):
    out, argv = first
    s = summary(out)
    assert s["status"] == "completed" and s["command"] == ["cpgflow", *argv]
    prov = s["provenance"]
    assert prov["job"] == "main" and prov["seed"] == 7 and prov["nonfinite"] == "raise"
    assert [x["given"] for x in prov["sets"]] == SETS
    force, noise = prov["sets"]
    assert force["target"] == "controller.gait.selector.force" and force["value"] == force["runs"] == 4
    assert noise["runs"] == {"FC1": 0.3, "GR": 0.01}
    assert prov["ticks"] == s["ticks"] == round(float(SECONDS) / prov["dt"])
    assert list(s["time_in_period_s"]) == ["4 (tripod)"]  # the --set was applied
    for name in ("cpgflow", "numpy", "pybullet"):
        assert prov["versions"][name] == version(name)
    assert prov["versions"]["python"] == platform.python_version()
    # the graph's YAML files, byte for byte: the closed loop, each subgraph, the world
    graph = prov["graph"]
    shipped = Graph.load("amos_wd06_closed_loop.yaml").source
    assert graph["file"] == shipped.name and graph["world_file"] == "world/my_world.yaml"
    used = set(graph_files(Graph.load(shipped))) | {graph["world_file"]}
    assert set(graph["files"]) == used and len(used) > 10
    for rel in used - {graph["world_file"]}:
        assert (out / "graph" / rel).read_bytes() == (shipped.parent / rel).read_bytes(), rel
    assert (out / "graph" / "world" / "my_world.yaml").read_bytes() == (
        WORLDS_DIR / "obstacles.yaml"
    ).read_bytes()


@pytest.mark.slow
def test_from_repeats_the_run_bit_identically_from_its_folder_alone(first, tmp_path):
    out, _ = first
    again = tmp_path / "again"
    assert main(["run", "--from", str(out), "--out", str(again), "-q"]) == 0
    a, b = arrays(out), arrays(again)
    assert a.keys() == b.keys() and {f"{P.ROBOT_BLOCK}.FC1", P.POSE} <= a.keys()
    for key in a:
        assert a[key].tobytes() == b[key].tobytes(), key
    s, r = summary(out), summary(again)
    assert r["provenance"]["repeat_of"] == str(out)
    assert r["provenance"]["sets"] == s["provenance"]["sets"] and r["seed"] == 7
    assert r["world"] == s["world"] and r["distance_m"] == s["distance_m"]
    # the repeat is a run folder like any: it repeats too, into the default folder beside it
    assert main(["run", "--from", str(again), "-q"]) == 0
    twice = tmp_path / "again-repeat"
    assert arrays(twice)[P.POSE].tobytes() == a[P.POSE].tobytes()


@pytest.mark.slow
def test_other_numpy_or_pybullet_is_a_warning_and_the_run_repeats(first, tmp_path, capsys):
    out, _ = first
    copy = tmp_path / "old"
    shutil.copytree(out, copy)
    s = summary(copy)
    s["provenance"]["versions"]["pybullet"] = "0.0.1"
    (copy / "summary.json").write_text(json.dumps(s))
    assert main(["run", "--from", str(copy), "-q"]) == 0
    err = capsys.readouterr().err
    assert "made with pybullet 0.0.1, this is" in err and "may differ in the last bits" in err
    assert summary(tmp_path / "old-repeat")["status"] == "completed"


def fake_run(folder: Path, **provenance) -> Path:
    """A run folder whose summary has ``provenance`` (no run needed to be refused)."""
    folder.mkdir(parents=True, exist_ok=True)
    versions = {n: version(n) for n in ("cpgflow", "numpy", "pybullet")} | {
        "python": platform.python_version()
    }
    prov = {
        "format": 1,
        "job": "main",
        "sets": [],
        "seed": 0,
        "ticks": 5,
        "nonfinite": "raise",
        "versions": versions,
        "graph": {"copied": True, "folder": "graph", "files": {}},
    }
    (folder / "summary.json").write_text(
        json.dumps({"status": "completed", "command": ["cpgflow", "run"], "provenance": prov | provenance})
    )
    return folder


def refused(argv: list[str], capsys) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return err


def test_from_refuses_what_it_cannot_repeat_exactly(tmp_path, capsys):
    run = str(tmp_path / "run")
    assert "--from /nowhere: no such run folder" in refused(["run", "--from", "/nowhere"], capsys)
    (tmp_path / "run").mkdir()
    assert "has no summary.json" in refused(["run", "--from", run], capsys)
    (tmp_path / "run" / "summary.json").write_text('{"status": "completed", "ticks": 5}')  # an old run folder
    assert "records no provenance" in refused(["run", "--from", run], capsys)
    (tmp_path / "run" / "summary.json").write_text('{"status": ')
    assert "cannot read its summary.json" in refused(["run", "--from", run], capsys)

    old = fake_run(tmp_path / "old", versions={"cpgflow": "0.0.1"})
    err = refused(["run", "--from", str(old)], capsys)
    assert f"made by cpgflow 0.0.1, this is cpgflow {version('cpgflow')}" in err
    assert "install cpgflow 0.0.1" in err and "cpgflow run" in err

    parcours = fake_run(tmp_path / "parcours", job="cpgflow experiment parcours")
    assert "which --from does not repeat" in refused(["run", "--from", str(parcours)], capsys)
    lost = fake_run(
        tmp_path / "lost",
        graph={"copied": True, "folder": "graph", "file": "a.yaml", "files": {"a.yaml": {"sha256": "0"}}},
    )
    assert "its copy of the graph lacks" in refused(["run", "--from", str(lost)], capsys)
    bare = fake_run(tmp_path / "bare")
    s = json.loads((bare / "summary.json").read_text())
    del s["provenance"]["ticks"], s["provenance"]["seed"]
    (bare / "summary.json").write_text(json.dumps(s))
    assert "its provenance lacks seed, ticks" in refused(["run", "--from", str(bare)], capsys)
    later = fake_run(tmp_path / "later", format=2)
    assert "its provenance is of format 2, not 1" in refused(["run", "--from", str(later)], capsys)


def test_from_takes_the_run_from_the_folder_and_never_overwrites_it(tmp_path, capsys, monkeypatch):
    run = fake_run(tmp_path / "run")
    for option in (["--seed", "3"], ["--set", "robot.seed=1"], ["--world", "flat"], ["--seconds", "1"]):
        err = refused(["run", "--from", str(run), *option], capsys)
        assert f"{option[0]}: --from {run} repeats the run with the {option[0]} it recorded" in err
    err = refused(["run", "--from", str(run), "--out", str(run)], capsys)
    assert "is the folder --from repeats: a repeat never overwrites its run" in err
    assert "applies to the main job" in refused(["run", "cpg.yaml", "--from", str(run)], capsys)
    assert "its graph was not copied into it" in refused(["run", "--from", str(run)], capsys)
    # a folder named "." (the default --out is its sibling): read, then its graph is loaded
    (run / "graph").mkdir()
    (run / "graph" / "top.yaml").write_text("blocks:\n  c: {type: Constant}\n")
    files = {"top.yaml": {"sha256": hashlib.sha256(b"blocks:\n  c: {type: Constant}\n").hexdigest()}}
    fake_run(run, graph={"copied": True, "folder": "graph", "file": "top.yaml", "files": files})
    monkeypatch.chdir(run)
    err = refused(["run", "--from", "."], capsys)
    assert "top.yaml" in err and "internal error" not in err


@pytest.mark.slow
def test_a_changed_copy_of_the_graph_is_refused(first, tmp_path, capsys):
    copy = tmp_path / "edited"
    shutil.copytree(first[0], copy)
    with open(copy / "graph" / "cpg.yaml", "a") as fh:
        fh.write("# edited\n")
    err = refused(["run", "--from", str(copy)], capsys)
    assert "cpg.yaml was changed since the run (its sha256 differs)" in err
    assert not (tmp_path / "edited-repeat").exists()


def test_graph_files_are_the_includes_as_named(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "inner.yaml").write_text(
        "blocks:\n  g: {type: Gain, inputs: {u: inputs.u}}\ninputs: {u: {default: 1.0}}\noutputs: {y: g.y}\n"
    )
    (tmp_path / "top.yaml").write_text(
        "blocks:\n  s: {graph: sub/inner.yaml}\n  t: {graph: sub/inner.yaml}\n"
    )
    assert graph_files(Graph.load(tmp_path / "top.yaml")) == {
        "top.yaml": tmp_path / "top.yaml",
        "sub/inner.yaml": tmp_path / "sub" / "inner.yaml",
    }
    (tmp_path / "out.yaml").write_text("blocks:\n  s: {graph: ../x/inner.yaml}\n")
    (tmp_path.parent / "x").mkdir(exist_ok=True)
    shutil.copy(tmp_path / "sub" / "inner.yaml", tmp_path.parent / "x" / "inner.yaml")
    with pytest.raises(ValueError, match="outside its graph's folder"):
        graph_files(Graph.load(tmp_path / "out.yaml"))


@pytest.mark.slow
def test_a_scenario_verdict_records_its_provenance(tmp_path, monkeypatch, capsys):
    from dataclasses import replace

    from cpgflow.experiments.scenarios.model import SCENARIOS

    monkeypatch.setitem(SCENARIOS, "level_floor", replace(SCENARIOS["level_floor"], seconds=1.0))
    argv = ["scenario", "level_floor", "--seed", "2", "--set", SETS[0], "--out", str(tmp_path), "-q"]
    assert main(argv) in (0, 1)  # a verdict on 1 s, whatever it is
    prov = json.loads((tmp_path / "level_floor_seed2.json").read_text())["provenance"]
    assert prov["job"] == "scenario level_floor" and prov["seed"] == 2 and prov["world"] == "scenario_level"
    assert prov["sets"][0]["given"] == SETS[0] and prov["sets"][0]["runs"] == 4
    assert prov["versions"]["cpgflow"] == version("cpgflow")
    graph = prov["graph"]
    assert graph["folder"] == "level_floor_seed2.graph" and graph["world_file"] == "world/scenario_level.yaml"
    copy = tmp_path / graph["folder"] / graph["world_file"]
    assert copy.read_bytes() == (WORLDS_DIR / "scenario_level.yaml").read_bytes()
    assert (tmp_path / graph["folder"] / graph["file"]).is_file()
