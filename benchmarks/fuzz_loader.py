"""The loader hunt: the properties of tests/runtime/test_fuzz_loader.py with 10,000 examples each.

Every input is loaded and validated; anything but success or a CpgflowError is a finding. Unlike
the test, the hunt does not stop at the first finding: it keeps the shortest input for each
distinct failure (exception type and the line of cpgflow that raised it) and prints them all::

    .venv/bin/python benchmarks/fuzz_loader.py                 # 10,000 examples per property
    .venv/bin/python benchmarks/fuzz_loader.py --examples 500  # a quick look
    .venv/bin/python benchmarks/fuzz_loader.py --measure       # time and memory of the hostile loads

It exits with 1 when it found anything. ``--measure`` times the loading (not the validation) of
an alias bomb, 5,000 levels of nesting and a generated 10,000-block graph, with peak memory.
"""

from __future__ import annotations

import argparse
import sys
import time
import traceback
import tracemalloc
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "runtime"))

import test_fuzz_loader as props  # noqa: E402
import yaml  # noqa: E402
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from cpgflow.runtime import Graph  # noqa: E402
from cpgflow.runtime.errors import CpgflowError  # noqa: E402

FOUND: dict[tuple[str, str], tuple[str, str]] = {}  # (type, where) -> (property, input)


def _where(exc: BaseException) -> str:
    frames = [
        f
        for f in traceback.extract_tb(exc.__traceback__)
        if "/cpgflow/" in f.filename or "/work/" in f.filename
    ]
    frames = [f for f in frames if "fuzz_loader" not in f.filename]
    f = frames[-1] if frames else traceback.extract_tb(exc.__traceback__)[-1]
    return f"{Path(f.filename).parent.name}/{Path(f.filename).name}:{f.lineno}"


def _record(prop: str, given_input: object) -> None:
    try:
        if isinstance(given_input, tuple):
            props.load_and_validate(*given_input)
        else:
            props.load_and_validate(given_input)
    except CpgflowError:  # load_and_validate lets these through only from Graph.from_yaml's base
        pass
    except Exception as exc:  # the finding
        key = (type(exc).__name__, _where(exc))
        text = given_input[0] if isinstance(given_input, tuple) else given_input
        shown = text if isinstance(text, str) else repr(text)
        if key not in FOUND or len(shown) < len(FOUND[key][1]):
            FOUND[key] = (prop, shown)


def hunt(examples: int) -> None:
    opts = settings(
        max_examples=examples,
        deadline=None,
        database=None,
        suppress_health_check=list(HealthCheck),
    )
    hunts = {
        "random YAML document": (props.documents, yaml.safe_dump),
        "random graph of real block types": (props.graphs, yaml.safe_dump),
        "random bytes": (st.binary(max_size=300), lambda b: b),
        "random YAML punctuation": (
            st.text(alphabet=st.sampled_from(list("{}[]:,-&*!|>'\"#<? \n\tab1.")), max_size=80),
            str,
        ),
    }

    def prop_runner(prop, strategy, make):
        @opts
        @given(strategy)
        def run(x):
            _record(prop, make(x))

        return run

    for prop, (strategy, make) in hunts.items():
        t0 = time.perf_counter()
        prop_runner(prop, strategy, make)()
        print(f"{prop}: {examples} examples in {time.perf_counter() - t0:.0f} s", flush=True)

    names = sorted(props.TEXTS)

    @opts
    @given(st.sampled_from(names), st.data())
    def mutated(name, data):
        _record("mutated shipped graph", (props._mutate(props.TEXTS[name], data), name))

    @opts
    @given(st.sampled_from(names), st.data())
    def flipped(name, data):
        raw = bytearray(props.TEXTS[name].encode())
        for _ in range(data.draw(st.integers(1, 4))):
            raw[data.draw(st.integers(0, len(raw) - 1))] = data.draw(st.integers(0, 255))
        _record("shipped graph with flipped bytes", (bytes(raw), name))

    for prop, fn in (("mutated shipped graph", mutated), ("shipped graph with flipped bytes", flipped)):
        t0 = time.perf_counter()
        fn()
        print(f"{prop}: {examples} examples in {time.perf_counter() - t0:.0f} s", flush=True)


def _attempt(load) -> str:
    try:
        return repr(load())
    except CpgflowError as exc:
        return str(exc)


def _measure(label: str, load) -> None:
    """Wall time of one load, then its peak traced memory in a second one (tracing slows it)."""
    t0 = time.perf_counter()
    result = _attempt(load)
    seconds = time.perf_counter() - t0
    tracemalloc.start()
    _attempt(load)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    print(f"{label}: {seconds * 1000:.0f} ms, peak {peak / 2**20:.1f} MiB -> {result[:150]}")


def alias_bomb() -> str:
    """The billion laughs: 9 levels of 9 aliases each (9^9 ≈ 387 M strings once expanded)."""
    lines = ['lol: &a ["lollollollollollol", "lollollollollollol", "lollollollollollol"]']
    for prev, name in zip("abcdefgh", "bcdefghi", strict=True):
        lines.append(f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 9) + "]")
    lines.append("blocks: *i")
    return "\n".join(lines) + "\n"


def generated_graph(n: int) -> str:
    """A chain of ``n`` blocks: a constant drive, then Gain blocks each reading the previous."""
    lines = ["name: chain", "blocks:", "  b0: {type: Constant, params: {value: 0.5}}"]
    lines += [f"  b{i}: {{type: Gain, params: {{k: 0.99}}, inputs: {{u: b{i - 1}.y}}}}" for i in range(1, n)]
    lines.append(f"probes: [b{n - 1}.y]")
    return "\n".join(lines) + "\n"


def measure() -> None:
    bomb = alias_bomb()
    _measure(f"alias bomb ({len(bomb.encode())} bytes)", lambda: Graph.from_yaml(bomb, "bomb.yaml"))
    nest = "blocks: " + "[" * 5000 + "]" * 5000 + "\n"
    _measure("5,000 levels of [", lambda: Graph.from_yaml(nest, "nest.yaml"))
    nest = "blocks: " + "{a: " * 5000 + "1" + "}" * 5000 + "\n"
    _measure("5,000 levels of {a:", lambda: Graph.from_yaml(nest, "nest.yaml"))
    text = generated_graph(10_000)
    _measure(
        f"10,000-block graph ({len(text) / 1e6:.2f} MB), load only", lambda: Graph.from_yaml(text, "big.yaml")
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--examples", type=int, default=10_000)
    ap.add_argument("--measure", action="store_true", help="time the hostile loads instead of hunting")
    args = ap.parse_args()
    if args.measure:
        measure()
        return 0
    hunt(args.examples)
    if not FOUND:
        print("found nothing")
        return 0
    print(f"\nfound {len(FOUND)} distinct failures:")
    for (kind, where), (prop, text) in sorted(FOUND.items()):
        print(f"\n--- {kind} at {where} ({prop}); shortest input:\n{text[:600]}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
