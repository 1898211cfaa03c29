"""The package itself (rlnav/__init__.py): its version, from pyproject.toml alone, and its
docstring (help(rlnav)), which must hold for a user who has only the wheel (issue 28)."""

import os
import pathlib
import re
import shutil
import subprocess
import sys
import textwrap
import tomllib

import gymnasium

import rlnav
from rlnav import _rlnav

ROOT = pathlib.Path(__file__).resolve().parents[2]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def test_version_is_pyprojects():
    assert rlnav.__version__ == PYPROJECT["project"]["version"]


def test_cmakes_project_version_agrees_with_pyproject():
    """CMakeLists.txt's project(rlnav VERSION ...) is a second spelling of the number until
    CMake reads it from pyproject.toml: they must not drift apart."""
    cmake = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    version = re.search(r"project\(\s*rlnav\s+VERSION\s+([0-9][^\s)]*)", cmake)
    assert version, "CMakeLists.txt: project(rlnav VERSION ...) not found"
    assert version[1] == PYPROJECT["project"]["version"]


def _import_copy(tmp_path: pathlib.Path, pyproject: str | None) -> str:
    """rlnav.__version__ of a copy of the package under tmp_path/tree/build/python (no
    distribution metadata describes it), with `pyproject` as tmp_path/tree/pyproject.toml."""
    tree = tmp_path / "tree"
    package = pathlib.Path(rlnav.__file__).parent
    shutil.copytree(package, tree / "build" / "python" / "rlnav",
                    ignore=shutil.ignore_patterns("__pycache__", "data"))
    # An installed manylinux wheel's extension finds its libraries in ../rlnav.libs (its RPATH).
    if (package.parent / "rlnav.libs").is_dir():
        shutil.copytree(package.parent / "rlnav.libs", tree / "build" / "python" / "rlnav.libs")
    if pyproject is not None:
        (tree / "pyproject.toml").write_text(pyproject, encoding="utf-8")
    env = dict(os.environ, PYTHONPATH=str(tree / "build" / "python"), PYTHONDONTWRITEBYTECODE="1")
    done = subprocess.run([sys.executable, "-c", "import rlnav; print(rlnav.__file__); "
                           "print(rlnav.__version__)"],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    file, version = done.stdout.split()
    assert pathlib.Path(file).is_relative_to(tree)
    return version


def test_a_build_tree_reads_the_source_trees_pyproject(tmp_path):
    """Without metadata of its own the package takes the version of the pyproject.toml above it
    (a build tree inside the source tree): the number is read, never written in Python."""
    assert _import_copy(tmp_path, '[project]\nname = "rlnav"\nversion = "9.8.7"\n') == "9.8.7"


def test_no_source_of_the_version_is_unknown(tmp_path):
    """Another project's pyproject.toml (or none) is not rlnav's version."""
    assert _import_copy(tmp_path, '[project]\nname = "other"\nversion = "1.2.3"\n') == "0+unknown"


# --- the docstring -------------------------------------------------------------------------

DOC = rlnav.__doc__


def test_the_docstrings_usage_runs(tmp_path):
    """Its indented examples, run in order as one script in an empty directory, print what the
    comments of their print lines say."""
    code = "".join(textwrap.dedent(b) for b in re.findall(r"(?:^    .*\n)+", DOC, re.M))
    expected = [line.split("#")[1].strip() for line in code.splitlines()
                if line.startswith("print(") and "#" in line]
    assert len(expected) >= 3
    script = tmp_path / "usage.py"
    script.write_text(code, encoding="utf-8")
    done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == expected


def test_every_name_the_docstring_gives_exists():
    names = set(re.findall(r"\brlnav\.([A-Za-z_][A-Za-z_0-9.]*[A-Za-z_0-9])", DOC))
    assert {"load_policy", "evaluate", "run_episodes", "RlnavVectorEnv"} <= names
    for dotted in names:
        target = rlnav
        for part in dotted.split("."):
            assert hasattr(target, part), f"rlnav.{dotted}"
            target = getattr(target, part)
    for env_id in re.findall(r"\brlnav/[A-Za-z]+-v[0-9]+", DOC):
        assert env_id in gymnasium.registry, env_id
    for model in re.findall(r"[\w-]+\.(?:policy|rlnn)\b", DOC):
        assert (rlnav.model_directory() / model).is_file(), model
    scenarios = re.findall(r"Rlnav\w*Env\(\"(\w+)\"|evaluate\(\"(\w+)\"|episodes\(\"(\w+)\"", DOC)
    scenarios = {name for group in scenarios for name in group if name}
    assert scenarios and scenarios <= set(rlnav.scenario_names())


def test_the_docstrings_controllers_are_the_run_layers():
    listed = re.search(r"controller by name \(([^)]*)\)", " ".join(DOC.split()))
    assert listed and listed[1] == _rlnav.controller_names()


def test_the_docstring_points_only_at_what_a_wheel_user_has():
    """No command line (the wheel installs the package alone); repository files only as files
    of the source distribution, and only files that exist; the README as the package's
    description, which it is (pyproject.toml's readme)."""
    assert not re.search(r"\brlnav (?:eval|run|train|check|plot|metrics|encoder)\b", DOC)
    flat = " ".join(DOC.split())
    paths = list(re.finditer(r"\b(?:docs|scenarios|models|examples|tools)/[\w./-]+\w", flat))
    assert paths
    for path in paths:
        assert (ROOT / path[0]).exists(), path[0]
        assert flat[path.end():].startswith(" in the source distribution"), path[0]
    assert "README is this package's description" in flat
    assert PYPROJECT["project"]["readme"] == "README.md"
    # The files named are in the sdist: none is under what it leaves out (docs/images, ...).
    excluded = PYPROJECT["tool"]["scikit-build"]["sdist"].get("exclude", [])
    for path in paths:
        assert not any(path[0] == e or path[0].startswith(e.rstrip("/") + "/") for e in excluded), \
            path[0]
    assert "http" not in DOC
