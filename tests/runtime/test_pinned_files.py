"""files.py: an atomic write leaves the old file or the new one, with a plain file's mode; a failure
is an OutputError that names the file, says what was kept and keeps the errno."""

from __future__ import annotations

import errno
import os
import stat

import pytest

from cpgflow.runtime.errors import RunError
from cpgflow.runtime.files import OutputError, output_error, write_atomic, write_csv


def test_an_output_error_says_what_was_kept(tmp_path):
    exc = output_error(tmp_path / "r.npz", OSError(28, "No space left on device"), "the chunks are kept")
    assert str(exc) == f"cannot write '{tmp_path / 'r.npz'}': No space left on device; the chunks are kept"
    assert (exc.filename, exc.errno) == (str(tmp_path / "r.npz"), 28)
    assert isinstance(exc, RunError) and isinstance(exc, OSError)


def test_an_output_error_without_a_strerror_gives_the_exception_text():
    exc = output_error("out.csv", OSError("the disk went away"))
    assert str(exc) == "cannot write 'out.csv': the disk went away"
    assert (exc.filename, exc.errno) == ("out.csv", None)


def test_an_output_error_made_without_a_path_has_no_filename():
    exc = OutputError("no file")
    assert (str(exc), exc.filename, exc.errno) == ("no file", None, None)


def test_a_text_is_written_as_utf8_into_new_folders(tmp_path):
    path = tmp_path / "a" / "b" / "g.yaml"
    write_atomic(str(path), "name: µ\n")
    assert path.read_bytes() == "name: µ\n".encode()
    assert os.listdir(path.parent) == ["g.yaml"]


def test_bytes_replace_the_old_file_in_an_existing_folder(tmp_path):
    path = tmp_path / "r.bin"
    path.write_bytes(b"old")
    write_atomic(path, b"\x00new")
    assert path.read_bytes() == b"\x00new"
    assert os.listdir(tmp_path) == ["r.bin"]


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o002, 0o664)])
def test_the_file_gets_the_mode_a_plain_open_gives(tmp_path, umask, mode):
    old = os.umask(umask)
    try:
        write_atomic(tmp_path / "f.txt", "x")
        assert os.umask(umask) == umask  # the process umask is left as it was
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "f.txt").st_mode) == mode


def test_while_writing_only_a_hidden_temporary_file_is_in_the_folder(tmp_path, monkeypatch):
    seen = []
    real = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: (seen.append(os.listdir(tmp_path)), real(fd)))
    write_atomic(tmp_path / "r.csv", "a\n")
    [[tmp]] = seen
    assert tmp.startswith(".r.csv.") and tmp.endswith(".tmp")
    assert os.listdir(tmp_path) == ["r.csv"]


def test_a_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path, monkeypatch):
    path = tmp_path / "r.csv"
    path.write_text("old")

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(OutputError) as err:
        write_atomic(path, "new")
    assert str(err.value) == f"cannot write '{path}': No space left on device"
    assert (err.value.filename, err.value.errno) == (str(path), errno.ENOSPC)
    assert err.value.__cause__ is None and err.value.__suppress_context__
    assert path.read_text() == "old"
    assert os.listdir(tmp_path) == ["r.csv"]


def test_a_folder_that_is_a_file_is_an_output_error_naming_the_path(tmp_path):
    (tmp_path / "f").write_text("")
    with pytest.raises(OutputError) as err:
        write_atomic(tmp_path / "f" / "g.yaml", "x")
    assert str(err.value) == f"cannot write '{tmp_path / 'f' / 'g.yaml'}': File exists"
    assert err.value.errno == errno.EEXIST


def test_an_output_error_from_below_passes_unchanged(tmp_path, monkeypatch):
    mine = OutputError("mine", "x", 5)

    def fail(*_):
        raise mine

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OutputError) as err:
        write_atomic(tmp_path / "g", "x")
    assert err.value is mine
    assert os.listdir(tmp_path) == []


def test_a_csv_has_its_header_then_its_rows_with_crlf_line_ends(tmp_path):
    write_csv(tmp_path / "t.csv", ["t", "name"], [(0.5, "a,b"), (1, 'say "x"')])
    assert (tmp_path / "t.csv").read_bytes() == b't,name\r\n0.5,"a,b"\r\n1,"say ""x"""\r\n'
