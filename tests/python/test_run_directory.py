"""rlnav.RunDirectory: the run directory rule of `rlnav run`, `eval` and `train`
(rlnav/run/run_directory.h), which rlnav.distributed's evaluate and train_apex write through."""
import pytest

from rlnav import _rlnav


def test_an_earlier_run_is_refused_replaced_or_reused(tmp_path):
    out = tmp_path / "run"
    with _rlnav.RunDirectory(out, "refuse", ["metrics.json"]) as d:
        assert d.path == out and d.open
        (out / "metrics.json").write_text("{}")
        (out / "notes.txt").write_text("mine")
    with pytest.raises(FileExistsError, match=r"already holds files; choose another directory or "
                                              r"pass force=True to replace the run in it"):
        _rlnav.RunDirectory(out, "refuse", ["metrics.json"])
    with _rlnav.RunDirectory(out, "reuse", ["metrics.json"]):
        assert (out / "metrics.json").exists()
    with _rlnav.RunDirectory(out, "replace", ["metrics.json"]):
        assert not (out / "metrics.json").exists()  # the run's output goes
        assert (out / "notes.txt").read_text() == "mine"  # anything else stays


def test_a_directory_in_use_is_refused_and_an_unused_one_removed(tmp_path):
    out = tmp_path / "a" / "b"
    first = _rlnav.RunDirectory(out)
    with pytest.raises(ValueError, match=r"out: '.*b' is in use: another rlnav process is "
                                         r"writing into it"):
        _rlnav.RunDirectory(out, "reuse")
    first.close()
    assert not first.open
    assert not (tmp_path / "a").exists()  # nothing was written: both levels it made go
    with pytest.raises(RuntimeError, match="closed"):
        first.keep()
    with pytest.raises(ValueError, match="existing: expected one of: refuse, replace, reuse"):
        _rlnav.RunDirectory(out, "overwrite")
    with pytest.raises(ValueError, match="out: expected a directory, got an empty path"):
        _rlnav.RunDirectory("")
