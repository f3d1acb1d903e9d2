"""A RecordingWriter's flush and close: what goes to which chunk file, what the joined file
holds (the ticks, the keys of a run of 0 ticks, dt), what a failure says and keeps, and that a
closed writer stays closed."""

import numpy as np
import pytest

from cpgflow.runtime import OutputError, Recording, RecordingWriter, RunError, recording


def ticks(t0: int, n: int) -> Recording:
    t = np.arange(t0, t0 + n)
    return Recording(t, {"a.y": t.astype(float)[:, None]}, 0.01)


def chunk_files(w: RecordingWriter) -> list[str]:
    return sorted(p.name for p in w.folder.iterdir())


def full_disk_at(monkeypatch, path):
    real = recording.write_atomic

    def write(target, data):
        if target == path:
            raise OutputError("no space left on device", target, 28)
        return real(target, data)

    monkeypatch.setattr(recording, "write_atomic", write)


def test_flush_writes_what_was_buffered_since_the_last_as_the_next_chunk(tmp_path):
    path = tmp_path / "r.npz"
    w = RecordingWriter(path, flush_seconds=3600.0)
    w.flush()  # nothing received: no chunk
    assert chunk_files(w) == []
    w.write(ticks(0, 4))  # the first: on disk at once
    w.write(ticks(4, 2))
    w.write(ticks(6, 3))
    assert chunk_files(w) == ["chunk-000000.npz"]
    w.flush()  # the two buffered ones, joined in one chunk
    w.flush()  # nothing new
    assert chunk_files(w) == ["chunk-000000.npz", "chunk-000001.npz"]
    second = Recording.load(w.folder / "chunk-000001.npz")
    assert second.t.tolist() == [4, 5, 6, 7, 8] and second["a.y"][:, 0].tolist() == [4, 5, 6, 7, 8]
    assert repr(w) == f"RecordingWriter({str(path)!r}, 9 ticks on disk)"
    assert w.close() == path
    joined = Recording.load(path)
    assert joined.t.tolist() == list(range(9)) and joined.dt == 0.01 and joined.complete
    assert joined["a.y"][:, 0].tolist() == list(range(9))
    assert not w.folder.exists()


def test_a_chunk_that_failed_stays_buffered_and_its_message_counts_the_ticks_kept(tmp_path, monkeypatch):
    path = tmp_path / "r.npz"
    w = RecordingWriter(path, flush_seconds=0.0)  # every write is a chunk
    w.write(ticks(0, 3))
    w.write(ticks(3, 4))
    third = w.folder / "chunk-000002.npz"
    full_disk_at(monkeypatch, third)
    with pytest.raises(OutputError) as err:
        w.write(ticks(7, 2))
    assert (err.value.filename, err.value.errno) == (str(third), 28)
    assert err.value.message == (
        f"no space left on device; the 7 ticks written before are kept in '{w.folder}' "
        f"(Recording.load('{path}') reads them)"
    )
    assert chunk_files(w) == ["chunk-000000.npz", "chunk-000001.npz"]
    monkeypatch.undo()  # the disk has room again: the buffered ticks go with the next flush
    w.close()
    assert Recording.load(path).t.tolist() == list(range(9))


def test_close_of_a_run_of_no_ticks_keeps_its_keys(tmp_path):
    w = RecordingWriter(tmp_path / "r", flush_seconds=3600.0)
    w.write(ticks(0, 0))
    assert chunk_files(w) == []
    path = w.close()
    assert path == tmp_path / "r.npz"
    rec = Recording.load(path)
    assert list(rec) == ["a.y"] and rec.ticks == 0 and rec["a.y"].shape == (0, 1)


def test_close_of_a_writer_given_nothing_writes_an_empty_recording(tmp_path):
    w = RecordingWriter(tmp_path / "r.npz")
    rec = Recording.load(w.close())
    assert list(rec) == [] and rec.t.tolist() == []


def test_a_closed_writer_stays_closed(tmp_path):
    path = tmp_path / "r.npz"
    w = RecordingWriter(path, flush_seconds=0.0)
    w.write(ticks(0, 2))
    assert w.close() == path
    path.unlink()
    assert w.close() == path and not path.exists()  # not written again
    with pytest.raises(RunError) as err:
        w.write(ticks(2, 2))
    assert str(err.value) == f"recording writer of '{path}' is closed"


def test_a_failed_close_keeps_the_chunks_and_can_be_retried(tmp_path, monkeypatch):
    path = tmp_path / "r.npz"
    w = RecordingWriter(path, flush_seconds=0.0)
    w.write(ticks(0, 0))
    full_disk_at(monkeypatch, path)
    with pytest.raises(OutputError) as err:
        w.close()
    assert (err.value.filename, err.value.errno) == (str(path), 28)
    assert err.value.message == "no space left on device; no ticks were written before"
    assert w.folder.is_dir() and not w.closed
    monkeypatch.undo()
    assert w.close() == path and w.closed and not w.folder.exists()
    assert list(Recording.load(path)) == ["a.y"]
