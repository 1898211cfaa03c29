"""``python -m rlnav`` (and the wheel's ``rlnav`` console script): the command line, run from
Python, with its exit code."""

import os
import pathlib
import subprocess
import sys

import rlnav.__main__ as cli


def _run(args, **env):
    environment = {k: v for k, v in os.environ.items() if k != "RLNAV_CLI"}
    environment.update(env)
    return subprocess.run([sys.executable, "-m", "rlnav", *args], capture_output=True, text=True,
                          env=environment, timeout=120)


def test_runs_the_named_command_line_with_its_exit_code(tmp_path):
    cli_path = os.environ["RLNAV_CLI"]
    done = _run(["check", "navigation"], RLNAV_CLI=cli_path)
    assert done.returncode == 0, done.stderr
    assert "CheckEnv: passed" in done.stdout
    bad = _run(["check", "no_such_scenario"], RLNAV_CLI=cli_path)
    assert bad.returncode == 2
    assert "unknown scenario 'no_such_scenario'" in bad.stderr


def test_without_a_command_line_says_where_it_looked():
    bundled = pathlib.Path(cli.__file__).resolve().parent / "bin" / "rlnav"
    if bundled.exists():  # an installed wheel: the bundled one runs
        done = _run(["--help"])
        assert done.returncode == 0 and "run" in done.stdout
        return
    done = _run(["--help"])
    assert done.returncode == 2
    assert "$RLNAV_CLI is not set and this package has none bundled" in done.stderr
    assert str(bundled) in done.stderr
    not_there = _run(["--help"], RLNAV_CLI="/nonexistent/rlnav")
    assert not_there.returncode == 2
    assert "'/nonexistent/rlnav' is not an executable file" in not_there.stderr


def test_rlnav_cli_naming_the_console_script_itself_is_an_error_not_a_loop(tmp_path):
    """$RLNAV_CLI set to the console script (a wrapper that runs this module) used to exec itself
    for ever; the second start now says what is wrong."""
    script = tmp_path / "rlnav"
    script.write_text(f"#!/bin/sh\nexec {sys.executable} -m rlnav \"$@\"\n")
    script.chmod(0o755)
    done = _run(["--help"], RLNAV_CLI=str(script))
    assert done.returncode == 2
    assert f"$RLNAV_CLI: {str(script)!r} is the rlnav console script" in done.stderr
    assert "point it at the rlnav executable" in done.stderr
