"""The long hunt over mutated graphs: 10,000 examples of tests/runtime/test_fuzz_graphs.py.

    python benchmarks/fuzz_graphs.py [--examples 10000]

Each example mutates a shipped graph as data (see the test module) and checks that load, flatten
and compile either succeed or raise a CpgflowError. Prints the first falsifying example, else
how many examples ran. The same run is ``pytest -m fuzz tests/runtime/test_fuzz_graphs.py``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1] / "tests" / "runtime"))

from test_fuzz_graphs import _property  # noqa: E402


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--examples", type=int, default=10_000)
    args = p.parse_args()
    t = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        _property(args.examples)(tmp_path=Path(tmp))
    seconds = time.perf_counter() - t
    print(f"{args.examples} mutated graphs: no exception other than CpgflowError ({seconds:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
