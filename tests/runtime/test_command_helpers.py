"""The checks every command makes of its output paths before it works (``writable_file``,
``writable_folder``) and the size text of the allocation limits: each branch, with its exact
message. /sys refuses new entries even to root, so an unwritable place needs no permissions."""

from __future__ import annotations

from pathlib import Path

import pytest

from cpgflow.runtime.block import size_text
from cpgflow.runtime.cliargs import CommandLineError
from cpgflow.runtime.commands import writable_file, writable_folder


def _message(call) -> str:
    with pytest.raises(CommandLineError) as err:
        call()
    return str(err.value)


def test_a_folder_is_made_with_its_parents_and_an_existing_one_is_taken(tmp_path):
    deep = tmp_path / "a" / "b" / "c"
    assert writable_folder("--out", deep) == deep
    assert deep.is_dir()
    (deep / "kept.txt").write_text("x")
    assert writable_folder("--out", str(deep)) == deep  # again: the same folder, its files kept
    assert (deep / "kept.txt").read_text() == "x"
    assert sorted(p.name for p in deep.iterdir()) == ["kept.txt"]  # the probe file is gone


def test_a_folder_that_is_a_file_or_lies_under_one_is_refused(tmp_path):
    f = tmp_path / "f.txt"
    f.write_text("x")
    assert _message(lambda: writable_folder("--out", f)) == (
        f"command line: --out {f}: is a file, not a folder"
    )
    under = f / "sub" / "dir"
    assert _message(lambda: writable_folder("--out", under)) == (
        f"command line: --out {under}: '{f}' is a file, not a folder"
    )


def test_a_folder_that_cannot_be_made_says_why_in_the_systems_words():
    assert _message(lambda: writable_folder("--dir", "/sys/cpgflow-never/x")) == (
        "command line: --dir /sys/cpgflow-never/x: cannot make or write the folder: Operation not permitted"
    )


def test_a_file_next_to_which_one_can_write_is_taken(tmp_path):
    assert writable_file("--record", tmp_path / "r.npz") == tmp_path / "r.npz"
    assert list(tmp_path.iterdir()) == []  # checked, nothing left behind, nothing made


def test_a_file_that_is_a_folder_or_has_no_folder_is_refused(tmp_path):
    assert _message(lambda: writable_file("--record", tmp_path)) == (
        f"command line: --record {tmp_path}: is a folder, not a file"
    )
    gone = tmp_path / "no" / "r.npz"
    assert _message(lambda: writable_file("--record", gone)) == (
        f"command line: --record {gone}: no folder '{gone.parent}'"
    )
    f = tmp_path / "f.txt"
    f.write_text("x")
    assert _message(lambda: writable_file("-o", f / "r.npz")) == (
        f"command line: -o {f / 'r.npz'}: '{f}' is no folder"
    )


def test_a_file_in_a_folder_that_takes_none_says_why():
    assert _message(lambda: writable_file("-o", Path("/sys/r.npz"))) == (
        "command line: -o /sys/r.npz: cannot write in '/sys': Permission denied"
    )


@pytest.mark.parametrize(
    "shape, text",
    [
        ((), "1 elements (8.0 B as float64)"),
        ((128,), "128 elements (1.0 KiB as float64)"),
        ((1000, 1000), "1,000,000 elements (7.6 MiB as float64)"),
        ((10**10,), "10,000,000,000 elements (74.5 GiB as float64)"),
        ((2**40, 2**30), "1,180,591,620,717,411,303,424 elements (8192.0 EiB as float64)"),  # no unit above
    ],
)
def test_sizes_are_told_in_binary_units_up_to_exbibytes(shape, text):
    assert size_text(shape) == text
