from pathlib import Path

import pytest

GRAPHS = Path(__file__).parent / "graphs"


@pytest.fixture(params=["single", "batched"])
def mode(request):
    """Run a test against both execution modes (after Nengo's simulator fixture)."""
    return request.param
