"""rlnav from Python: the C++ environments as Gymnasium and PettingZoo environments, a native
vector env, trained policies, the frozen encoder, episode records, metrics and figures.

    import gymnasium, rlnav
    env = gymnasium.make("rlnav/Navigation-v0")
    metrics = rlnav.evaluate("navigation", "navigation_sac.policy")   # Table 5.1 protocol

See docs/python.md.
"""

from rlnav import _data  # noqa: F401  (points the core at the wheel's scenarios and models)
from rlnav._rlnav import (
    EpisodeRecord,
    RobotTrack,
    model_directory,
    scenario_directory,
    scenario_names,
)
from rlnav.env import REGISTERED, EnvFactory, RlnavEnv, make
from rlnav.parallel import FormationParallelEnv, RlnavParallelEnv
from rlnav.policies import (Encoder, FollowerShield, Policy, evaluate, load_encoder, load_policy,
                            run_episodes)
from rlnav.records import metrics, read_record, time_series_image, trajectory_image
from rlnav.vector import RlnavVectorEnv

__all__ = [
    "EnvFactory", "Encoder", "EpisodeRecord", "FollowerShield", "FormationParallelEnv", "Policy",
    "RlnavEnv", "RlnavParallelEnv", "RlnavVectorEnv", "RobotTrack", "evaluate", "load_encoder",
    "load_policy", "make", "metrics", "model_directory", "read_record", "run_episodes", "scenario_directory",
    "scenario_names", "time_series_image", "trajectory_image",
]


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
