"""``python -m rlnav ...`` and the wheel's ``rlnav`` console script: the ``rlnav`` command line
(``rlnav run``, ``eval``, ``train``, ``plot``, ...; ``rlnav --help``).

It runs the executable named by ``$RLNAV_CLI`` if set, else the one the wheel bundles
(``rlnav/bin/rlnav``), with the package's scenarios and models (``rlnav._data`` sets
``$RLNAV_SCENARIO_DIR`` and ``$RLNAV_MODEL_DIR`` when the package has its own copy); its exit
code is the command's. A package without either (a build tree on ``PYTHONPATH``) says where the
command line is instead."""

from __future__ import annotations

import os
import pathlib
import sys


#: Set just before exec to this process's id and the executable's resolved path (see
#: executable()): exec keeps the process id, so only the exec'd program itself matches it, not a
#: process it starts.
_EXEC_MARKER = "RLNAV_CLI_EXEC"


def _marker(program: pathlib.Path) -> str:
    return f"{os.getpid()}:{program.resolve()}"


def _bundled() -> pathlib.Path:
    return pathlib.Path(__file__).resolve().parent / "bin" / "rlnav"


def executable() -> pathlib.Path:
    """The ``rlnav`` executable this package runs: ``$RLNAV_CLI``, else the bundled one. Raises
    FileNotFoundError naming both places when neither exists."""
    from rlnav import _data  # noqa: F401  (the environment the command line reads)

    named = os.environ.get("RLNAV_CLI")
    if named:
        path = pathlib.Path(named)
        if not (path.is_file() and os.access(path, os.X_OK)):
            raise FileNotFoundError(f"$RLNAV_CLI: {named!r} is not an executable file")
        # $RLNAV_CLI naming this console script (or `python -m rlnav` through it) would exec
        # itself for ever: the marker says that this process was started by that exec.
        if os.environ.get(_EXEC_MARKER) == _marker(path):
            raise FileNotFoundError(
                f"$RLNAV_CLI: {named!r} is the rlnav console script, which runs $RLNAV_CLI: "
                f"point it at the rlnav executable ({_bundled()}, or build/release/tools/rlnav) "
                f"or unset it")
        return path
    bundled = _bundled()
    if bundled.is_file():
        return bundled
    raise FileNotFoundError(
        f"no rlnav command line: $RLNAV_CLI is not set and this package has none bundled "
        f"({bundled} does not exist: a wheel has it; a source build has it at "
        f"build/release/tools/rlnav, or set RLNAV_CLI)")


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    try:
        program = executable()
    except FileNotFoundError as e:
        print(f"rlnav: {e}", file=sys.stderr)
        return 2
    os.environ[_EXEC_MARKER] = _marker(program)
    os.execv(program, [str(program), *args])  # replaces this process; returns only on failure
    return 127  # pragma: no cover


if __name__ == "__main__":
    sys.exit(main())
