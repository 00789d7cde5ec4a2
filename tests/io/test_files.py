"""write_atomic: a unique temporary created exclusively beside the target, then a rename; a planted link is
never followed, concurrent writers never share a temporary, and a reader sees the old or the new file whole."""
from __future__ import annotations

import os
import stat
import threading

import pytest

from slung_mj.files import write_atomic


def test_planted_link_at_the_old_temporary_name_is_not_followed(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    target = tmp_path / "summary.json"
    (tmp_path / "summary.json.part").symlink_to(victim)  # the fixed name the writer used to use
    write_atomic(target, b"{}")
    assert victim.read_text() == "precious" and target.read_bytes() == b"{}"


def test_link_at_the_target_is_replaced_not_followed(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    target = tmp_path / "config.json"
    target.symlink_to(victim)
    write_atomic(target, b"new")
    assert victim.read_text() == "precious"
    assert not target.is_symlink() and target.read_bytes() == b"new"


def test_mode_is_a_plain_files(tmp_path):
    old = os.umask(0o022)
    try:
        write_atomic(tmp_path / "a", b"x")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a").stat().st_mode) == 0o644


def test_concurrent_writers_all_succeed_and_leave_a_whole_file(tmp_path):
    target = tmp_path / "shared.json"
    errors = []
    payloads = [bytes([65 + i]) * 100_000 for i in range(6)]

    def writer(data):
        try:
            for _ in range(100):
                write_atomic(target, data)
        except OSError as exc:  # the fixed temporary name failed 250 of 600 such writes
            errors.append(exc)
    threads = [threading.Thread(target=writer, args=(p,)) for p in payloads]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert target.read_bytes() in payloads
    assert [p.name for p in tmp_path.iterdir()] == ["shared.json"]  # no temporary left behind


def test_failed_write_leaves_no_temporary(tmp_path, monkeypatch):
    def boom(fd):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(os, "fsync", boom)
    with pytest.raises(OSError):
        write_atomic(tmp_path / "a.json", b"x")
    assert list(tmp_path.iterdir()) == []
