"""The package's metadata: the pins of pyproject.toml and of the test venv agree, and the
registered ids and data directories are what the docs say."""

import pathlib
import re
import tomllib

import gymnasium

import rlnav

ROOT = pathlib.Path(__file__).resolve().parents[2]


def pins(lines):
    out = {}
    for line in lines:
        line = line.split("#")[0].strip()
        if line:
            name, version = re.fullmatch(r"([A-Za-z0-9_.-]+)==([0-9][^ ;]*)", line).groups()
            out[name.lower()] = version
    return out


def test_every_dependency_is_pinned_and_the_venv_uses_the_same_pins():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    runtime = pins(project["project"]["dependencies"])
    build = pins(project["build-system"]["requires"])
    test = pins(project["project"]["optional-dependencies"]["test"])
    distributed = pins(project["project"]["optional-dependencies"]["distributed"])
    packaging = pins(project["project"]["optional-dependencies"]["packaging"])
    venv = pins((ROOT / "python" / "requirements-dev.txt").read_text().splitlines())
    assert set(runtime) == {"numpy", "gymnasium", "pettingzoo"}
    assert set(distributed) == {"ray"}
    assert set(packaging) == {"build", "auditwheel"}
    assert {**runtime, **build, **test, **distributed, **packaging} == venv


def test_the_installed_versions_are_the_pinned_ones():
    """The run-time dependencies and pytest are always installed; the build tools only in the
    venv of scripts/test.sh (pip builds a wheel in an isolated environment of its own)."""
    import importlib.metadata

    venv = pins((ROOT / "python" / "requirements-dev.txt").read_text().splitlines())
    build_only = {"pybind11", "scikit-build-core", "build", "auditwheel"}
    for name, version in venv.items():
        try:
            installed = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            assert name in build_only, name
            continue
        assert installed == version, name


def test_registered_ids_and_data_directories():
    for env_id, scenario in rlnav.REGISTERED.items():
        spec = gymnasium.spec(env_id)
        assert spec.kwargs == {"scenario": scenario}
        assert spec.vector_entry_point == "rlnav.vector:RlnavVectorEnv"
    names = rlnav.scenario_names()
    assert {"navigation", "leader_train", "follower_train", "triangle_near_slots"} <= set(names)
    assert (rlnav.model_directory() / "navigation_sac.policy").is_file()
