"""The example notebooks run from top to bottom, on small sizes (CPGFLOW_NOTEBOOK_SMALL=1), in a
real Jupyter kernel, from a folder outside the repository; any cell that raises fails the test."""

import base64
import re
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = Path(__file__).resolve().parents[2] / "examples" / "notebooks"
NAMES = ["quickstart.ipynb", "chaotic_cpg.ipynb", "closed_loop.ipynb"]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _outputs(book, kind: str):
    return [o for c in book.cells if c.cell_type == "code" for o in c.outputs if o.output_type == kind]


def _text(book) -> str:
    streams = "".join(o.text for o in _outputs(book, "stream"))
    results = "".join(o.data.get("text/plain", "") for o in _outputs(book, "execute_result"))
    return streams + results


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    """Execute each notebook once per worker, on small sizes; {name: executed notebook}."""
    done: dict[str, nbformat.NotebookNode] = {}

    def run(name: str) -> nbformat.NotebookNode:
        if name not in done:
            book = nbformat.read(NOTEBOOKS / name, as_version=4)
            folder = tmp_path_factory.mktemp(name.removesuffix(".ipynb"))
            mp = pytest.MonkeyPatch()
            mp.setenv("CPGFLOW_NOTEBOOK_SMALL", "1")
            mp.delenv("MPLBACKEND", raising=False)  # the kernel's inline backend shows the figures
            try:
                NotebookClient(
                    book, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(folder)}}
                ).execute()
            finally:
                mp.undo()
            done[name] = book
        return done[name]

    return run


@pytest.mark.parametrize("name", NAMES)
def test_notebook_is_stored_valid_and_without_outputs(name):
    book = nbformat.read(NOTEBOOKS / name, as_version=4)
    nbformat.validate(book)
    code = [c for c in book.cells if c.cell_type == "code"]
    assert code and all(not c.outputs and c.execution_count is None for c in code)
    # the first code cell is the parameters cell that reads the small-sizes switch
    assert "parameters" in code[0].metadata.get("tags", [])
    assert "CPGFLOW_NOTEBOOK_SMALL" in code[0].source


@pytest.mark.parametrize("name", NAMES)
def test_notebook_runs_and_draws(name, executed):
    book = executed(name)  # nbclient raises CellExecutionError on the first failing cell
    assert not _outputs(book, "error")
    figures = [o.data["image/png"] for o in _outputs(book, "display_data") if "image/png" in o.data]
    assert len(figures) >= 3
    assert all(base64.b64decode(f).startswith(PNG_MAGIC) for f in figures)
    # every graph shows itself as its wiring diagram
    shown = _outputs(book, "execute_result") + _outputs(book, "display_data")
    assert any("image/svg+xml" in o.data for o in shown)


def test_quickstart_swap_and_restore_repeat_the_run(executed):
    text = _text(executed("quickstart.ipynb"))
    assert "restored: the same ticks again give the same values: True" in text
    assert "ParameterError" in text  # the bad parameter value was refused with cpgflow's error
    # the saved file kept the shipped graph's comments
    assert "# The smallest recurrent network" in text


def test_closed_loop_notebook_walks_and_shows_its_video(executed):
    book = executed("closed_loop.ipynb")
    text = _text(book)
    assert "ticks (4.0 s simulated)" in text
    summary = [o.data["text/plain"] for o in _outputs(book, "execute_result") if "distance_m" in str(o.data)]
    assert summary and "'falls': 0" in summary[0]
    # 4 s at 8 frames per second, frame 0 included; embedded in the page as an MP4
    assert re.search(r"video: 33 frames, 320x180 at 8 fps, .+ renderer in", text)
    html = [o.data["text/html"] for o in _outputs(book, "execute_result") if "text/html" in o.data]
    video = [h for h in html if "<video" in h]
    assert video and re.search(r'src="data:video/mp4;base64,([A-Za-z0-9+/=]{1000,})"', video[0])
