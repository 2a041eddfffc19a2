"""Atomic writes and their errors, on plain files."""

import resource
import subprocess
import sys

import pytest

from cc_drake.files import WriteError, write_bytes_atomic


def _limited(limit_bytes):
    def set_limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))
    return set_limit


def test_a_write_over_the_file_size_limit_names_the_file_and_leaves_the_old_one(tmp_path):
    target = tmp_path / "big.bin"
    target.write_bytes(b"old")
    code = ("import sys; from pathlib import Path; from cc_drake.files import "
            "write_bytes_atomic; write_bytes_atomic(Path(sys.argv[1]), b'x' * 100000)")
    done = subprocess.run([sys.executable, "-c", code, str(target)], capture_output=True,
                          text=True, preexec_fn=_limited(10000))
    assert done.returncode == 1
    assert f"WriteError: could not write {target}: File too large (errno 27)" in done.stderr
    assert target.read_bytes() == b"old"
    assert list(tmp_path.iterdir()) == [target]  # no temporary file left


def test_a_write_error_is_an_oserror_naming_the_path(tmp_path):
    with pytest.raises(WriteError, match=f"could not write {tmp_path}/no/such/x.bin: No such "
                       "file or directory"):
        write_bytes_atomic(tmp_path / "no" / "such" / "x.bin", b"x")
