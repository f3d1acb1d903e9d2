"""A third-party block library is a package that declares an entry point: once installed, graph
files name its blocks by their short type names and `cpgflow blocks` lists them.

The plug-in is built and installed with pip (no network: no build isolation, no dependencies)
into a folder of its own that the subprocesses put on their path, so the suite's environment is
left as it was."""

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

PLUGIN = {
    "pyproject.toml": """
        [build-system]
        requires = ["setuptools"]
        build-backend = "setuptools.build_meta"

        [project]
        name = "cpgflow-demo-plugin"
        version = "0.1"

        [project.entry-points."cpgflow.blocks"]
        demo = "cpgflow_demo_plugin"

        [tool.setuptools]
        packages = ["cpgflow_demo_plugin"]
        """,
    "cpgflow_demo_plugin/__init__.py": '''
        """A one-block library: a leaky integrator."""
        from pydantic import BaseModel

        from cpgflow.runtime import Block, In, Out, State, register


        @register
        class LeakyIntegrator(Block):
            """y(t+1) = a·y(t) + u(t)."""

            class Params(BaseModel):
                a: float = 0.5

            inputs = (In("u"),)
            outputs = (Out("y", state="y"),)
            states = (State("y"),)

            def update(self, u, y):
                return self.a * y + u
        ''',
}

GRAPH = """\
name: uses_the_plugin
blocks:
  drive: {type: Constant, params: {value: 1.0}}
  leak: {type: LeakyIntegrator, params: {a: 0.5}, inputs: {u: drive.y}}
probes: [leak.y]
"""


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("plugin")
    for name, text in PLUGIN.items():
        (root / "src" / name).parent.mkdir(parents=True, exist_ok=True)
        (root / "src" / name).write_text(textwrap.dedent(text).lstrip())
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "-q",
            "--no-deps",
            "--no-build-isolation",
            "--target",
            str(root / "site"),
            str(root / "src"),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    return root / "site"


def cpgflow(site: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {"PYTHONPATH": str(site), "PATH": "/usr/bin:/bin"}
    return subprocess.run(
        [sys.executable, "-m", "cpgflow.runtime.cli", *args], capture_output=True, text=True, cwd=cwd, env=env
    )


def test_a_plugin_block_is_used_from_yaml_by_its_short_name(site, tmp_path):
    (tmp_path / "g.yaml").write_text(GRAPH)
    r = cpgflow(site, "validate", "g.yaml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    r = cpgflow(site, "run", "g.yaml", "--ticks", "4", "--record", "out.npz", "-q", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    import numpy as np

    with np.load(tmp_path / "out.npz") as z:
        assert z["leak.y"][:, 0].tolist() == [0.0, 1.0, 1.5, 1.75]


def test_a_plugin_block_appears_in_cpgflow_blocks(site, tmp_path):
    r = cpgflow(site, "blocks", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    rows = {row["type"]: row for row in json.loads(r.stdout)}
    assert rows["LeakyIntegrator"]["module"] == "cpgflow_demo_plugin"
    assert "TanhNeuron" in rows
    r = cpgflow(site, "blocks", "LeakyIntegrator", cwd=tmp_path)
    assert r.stdout.startswith("LeakyIntegrator: y(t+1) = a·y(t) + u(t).")


def test_without_the_plugin_the_short_name_is_unknown(tmp_path):
    (tmp_path / "g.yaml").write_text(GRAPH)
    r = subprocess.run(
        [sys.executable, "-m", "cpgflow.runtime.cli", "validate", "g.yaml"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert r.returncode == 2
    assert "g.yaml:4:16: unknown block type 'LeakyIntegrator'" in r.stderr
