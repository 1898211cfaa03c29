"""rlnav: physics-backed mobile-robot navigation environments (Bullet physics, FCL distances),
written in C++ and used from Python as Gymnasium and PettingZoo environments, with a native
vector env, the shipped trained policies, the frozen obstacle encoder, episode records, metrics
and figures.

A shipped policy drives a registered env (importing rlnav registers rlnav/Navigation-v0,
rlnav/Leader-v0 and rlnav/Follower-v0; rlnav.make(name) builds any scenario of
rlnav.scenario_names(), or a scenario YAML file):

    import gymnasium, rlnav
    env = gymnasium.make("rlnav/Navigation-v0")
    policy = rlnav.load_policy("navigation_sac.policy")   # the shipped SAC agent
    obs, info = env.reset(seed=42)
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy.act(obs))
        done = terminated or truncated
    print(info["reason"])                                              # success

A scenario's episodes, with a policy file or a classical controller by name (go-to-goal, apf,
dwa, follow, random), give its metrics or its episode records: by default its evaluation protocol
(navigation's: 10 fixed starts and seeds), with episodes=N that many drawn starts:

    metrics = rlnav.evaluate("navigation", "navigation_sac.policy")
    print(metrics["success_rate"], round(metrics["reward_mean"], 2))   # 1.0 520.62
    records = rlnav.run_episodes("navigation", "go-to-goal", episodes=3)
    print(len(records), records[0].reason)                            # 3 success

rlnav.RlnavVectorEnv("navigation", num_envs=16) steps many envs on C++ threads (also
gymnasium.make_vec(id, num_envs=16, vectorization_mode="vector_entry_point")), and
rlnav.RlnavParallelEnv("triangle_near_slots") is a formation as a PettingZoo ParallelEnv.
help(rlnav.RlnavEnv), and on the other names of rlnav.__all__, says more. The full guide is
docs/python.md in the source distribution (the sdist, or a checkout of the repository); the
project README is this package's description
(importlib.metadata.metadata("rlnav")["Description"]).
"""

from rlnav import _data  # noqa: F401  (points the core at the wheel's scenarios and models)
from rlnav._rlnav import (
    EpisodeRecord,
    ExistingRunError,
    RobotTrack,
    RunDirectory,
    model_directory,
    scenario_directory,
    scenario_names,
)
from rlnav.env import REGISTERED, EnvFactory, RlnavEnv, make
from rlnav.parallel import FormationParallelEnv, RlnavParallelEnv
from rlnav.parallel_vector import RlnavParallelVectorEnv
from rlnav.policies import (Encoder, FollowerShield, Policy, evaluate, load_encoder, load_policy,
                            run_episodes)
from rlnav.records import metrics, read_record, time_series_image, trajectory_image
from rlnav.vector import RlnavVectorEnv

__all__ = [
    "EnvFactory", "Encoder", "EpisodeRecord", "ExistingRunError", "FollowerShield", "FormationParallelEnv", "Policy",
    "RlnavEnv", "RlnavParallelEnv", "RlnavParallelVectorEnv", "RlnavVectorEnv", "RobotTrack", "RunDirectory", "evaluate", "load_encoder",
    "load_policy", "make", "metrics", "model_directory", "read_record", "run_episodes", "scenario_directory",
    "scenario_names", "time_series_image", "trajectory_image",
]


def _version() -> str:
    """The version of this copy of the package, from its one source, pyproject.toml: as the
    installed distribution's metadata holds it (a wheel, whose files include this one), else as
    the source tree's pyproject.toml says (a build tree or a checkout on PYTHONPATH, which has no
    metadata), else "0+unknown"."""
    import importlib.metadata
    import pathlib

    here = pathlib.Path(__file__).resolve()
    try:
        dist = importlib.metadata.distribution("rlnav")
        if pathlib.Path(dist.locate_file("rlnav/__init__.py")).resolve() == here:
            return dist.version
    except importlib.metadata.PackageNotFoundError:
        pass
    import tomllib

    for directory in here.parents:
        pyproject = directory / "pyproject.toml"
        try:
            project = tomllib.loads(pyproject.read_text(encoding="utf-8")).get("project", {})
        except (OSError, tomllib.TOMLDecodeError):
            continue  # none here, or another project's that does not parse
        if project.get("name") == "rlnav":
            return project["version"]
    return "0+unknown"


__version__ = _version()


def _register() -> None:
    import gymnasium

    for env_id, scenario in {**REGISTERED, "rlnav/Scenario-v0": "navigation"}.items():
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point="rlnav.env:RlnavEnv",
            vector_entry_point="rlnav.vector:RlnavVectorEnv",
            kwargs={"scenario": scenario},
            disable_env_checker=False,
        )


_register()
