"""What a block's call receives for an unconnected input with a default (a Python scalar in the
single mode, an array of its own in the batched one, in the port's dtype), and the ``stack`` of
the maths namespaces."""

import numpy as np
import pytest

from cpgflow.runtime import Block, Graph, In, Out, mathns


class Seen(Block):
    """Passes its inputs through and keeps what its ``output`` was called with."""

    inputs = (
        In("u", default=2),
        In("v", shape=(2,), default=1.5),
        In("n", "int64", default=3),
        In("w", shape=(2,), default=[1, -1]),
    )
    outputs = (Out("y"), Out("z", shape=(2,)))
    calls: list = []

    def output(self, u, v, n, w):
        Seen.calls.append((u, v, n, w))
        return u * n, v + w


@pytest.mark.parametrize("mode, batch", [("single", 1), ("batched", 1), ("batched", 2)])
def test_an_input_left_to_its_default_is_a_value_of_its_port(mode, batch):
    Seen.calls.clear()
    g = Graph("defaults")
    g.add("seen", Seen)
    g.probe("seen.y").probe("seen.z")
    rec = g.build(mode=mode, batch=batch).run(3)
    assert rec["seen.y"].tolist() == [[6.0] * batch] * 3
    assert rec["seen.z"].tolist() == [[[2.5, 0.5]] * batch] * 3
    u, v, n, w = Seen.calls[-1]
    # a writable array, like the output of a block wired to the port
    assert v.flags.writeable and w.flags.writeable
    if mode == "single":
        assert (type(u), u, type(n), n) == (float, 2.0, int, 3)
        assert (v.shape, v.dtype, w.dtype) == ((2,), np.float64, np.float64)
        assert w.tolist() == [1.0, -1.0]
    else:
        assert (u.shape, u.dtype, u.tolist()) == ((batch,), np.float64, [2.0] * batch)
        assert (n.shape, n.dtype, n.tolist()) == ((batch,), np.int64, [3] * batch)
        assert (v.shape, w.shape, w.dtype) == ((batch, 2), (batch, 2), np.float64)
        assert w.tolist() == [[1.0, -1.0]] * batch
        assert u.flags.writeable and n.flags.writeable


def test_stack_of_scalars_is_a_vector_in_the_single_mode():
    out = mathns.single.stack([1.0, 2, np.float64(3.5), np.int64(4)])
    assert isinstance(out, np.ndarray) and out.shape == (4,) and out.tolist() == [1.0, 2.0, 3.5, 4.0]


@pytest.mark.parametrize("ns", [mathns.single, mathns.batched])
def test_stack_of_arrays_stacks_along_a_new_last_axis(ns):
    a = np.array([[1.0, 2.0], [3.0, 4.0]])
    out = ns.stack([a, 10 * a, 100 * a])
    assert out.shape == (2, 2, 3)
    assert out[1, 0].tolist() == [3.0, 30.0, 300.0]
    assert out[0, 1].tolist() == [2.0, 20.0, 200.0]


def test_stack_of_a_scalar_and_an_array_broadcasts_in_neither_mode():
    with pytest.raises(ValueError):
        mathns.single.stack([1.0, np.array([2.0, 3.0])])
