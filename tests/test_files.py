"""Output paths are checked before any work, and nothing is written by the check."""

import os

import pytest

from roughdog import RoughdogError
from roughdog.files import check_output


def test_a_writable_path_passes_and_the_check_writes_nothing(tmp_path):
    assert check_output(tmp_path / "a" / "b" / "r.json", what="--json", suffixes=(".json",))
    assert check_output(tmp_path / "new", what="--out", directory=True)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "make, kwargs, message",
    [
        (lambda d: d, {}, "is a folder"),
        (lambda d: d / "f.txt", {"directory": True}, "not a folder"),
        (lambda d: d / "f.txt" / "x.json", {}, "is not a folder"),
        (lambda d: d / "f.txt" / "deeper" / "x.json", {}, "is not a folder"),
        (lambda d: d / "x.txt", {"suffixes": (".png",)}, "must end in .png"),
    ],
)
def test_unwritable_outputs_are_refused(tmp_path, make, kwargs, message):
    (tmp_path / "f.txt").write_text("keep")
    with pytest.raises(RoughdogError, match=message):
        check_output(make(tmp_path), what="-o", **kwargs)
    assert (tmp_path / "f.txt").read_text() == "keep"


def test_a_place_that_takes_no_files_is_refused():
    with pytest.raises(RoughdogError, match="cannot write in /proc"):
        check_output("/proc/x.json", what="--json")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_folder_is_refused(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    with pytest.raises(RoughdogError, match="cannot write"):
        check_output(ro / "x.json", what="--json")
