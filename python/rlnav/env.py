"""rlnav's single-agent envs (navigation, leader, follower) as Gymnasium environments."""

from __future__ import annotations

import os
from typing import Any, SupportsFloat

import gymnasium
import numpy as np
from gymnasium import spaces

from rlnav import _rlnav

#: Gymnasium ids registered by ``import rlnav`` and the scenario each one builds.
REGISTERED = {
    "rlnav/Navigation-v0": "navigation",
    "rlnav/Leader-v0": "leader_train",
    "rlnav/Follower-v0": "follower_train",
}


#: The bound that stands for "unbounded" in the spaces (half the largest float64, so that
#: ``high - low`` stays finite and ``Box.sample`` works). The C++ spaces say +-inf for unbounded
#: elements (positions, speeds); Gymnasium's checker calls an infinite bound "probably too low".
#: Observations are always finite (numerical trouble truncates the episode), far inside this.
UNBOUNDED = float(np.finfo(np.float64).max / 2)


def _box(low: np.ndarray, high: np.ndarray) -> spaces.Box:
    """The Gymnasium space of a C++ Box, infinite bounds replaced by +-UNBOUNDED."""
    return spaces.Box(
        low=np.maximum(low, -UNBOUNDED), high=np.minimum(high, UNBOUNDED), dtype=np.float64
    )


def _start_poses(core: _rlnav.Env, options: dict[str, Any]) -> list | None:
    """The poses of reset options "poses" (one per world robot) or "start" (a one-robot world),
    for core.reset(seed, poses), which checks the seed first, then the poses as ``rlnav eval
    --seeds`` does (inside the workspace, clear of the obstacles), and uses them for that reset
    only."""
    unknown = set(options) - {"start", "poses"}
    if unknown:
        raise ValueError(f"options: unknown keys {sorted(unknown)} (expected 'start' or 'poses')")
    if "start" in options and "poses" in options:
        raise ValueError("options: expected 'start' or 'poses', got both")
    if "start" in options:
        if len(core.robots) != 1:
            raise ValueError(
                f"options['start']: env '{core.name}' has {len(core.robots)} robots: give "
                f"options['poses'], one [x, y, theta] per robot"
            )
        return [list(options["start"])]
    if "poses" in options:
        return [list(p) for p in options["poses"]]
    return None


class RlnavEnv(gymnasium.Env[np.ndarray, np.ndarray]):
    """A scenario's single-agent env (its ``env:`` is navigation, leader or follower).

    ``scenario`` is a built-in name (:func:`rlnav.scenario_names`) or a YAML file. Observations
    and actions are float64 arrays; actions are clipped to the action space by the env, a wrong
    shape or a non-finite value raises ValueError with the C++ message. ``info`` holds every
    reward term by name (their sum is the reward), ``d_min``, ``d_goal``, ``reason``, ``time``
    and ``step``. ``reset(options={"poses": [[x, y, theta], ...]})`` starts the episode from
    one pose per world robot (``env.core.robots`` order; the follower env's leader first), and
    ``options={"start": [x, y, theta]}`` is the same for a one-robot world. With
    ``render_mode="rgb_array"`` (or ``record=True``) every episode is recorded and
    :meth:`render` draws it so far. Built and driven through the generic ``rlnav::EnvBase``
    interface and its ``EnvSpec`` alone; a multi-agent scenario is refused (use
    :class:`rlnav.RlnavParallelEnv`).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        scenario: str | os.PathLike = "navigation",
        render_mode: str | None = None,
        record: bool = False,
        render_size: tuple[int, int] = (640, 480),  # pixels; at least 480 x 360
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        self._core = _rlnav.Env(os.fspath(scenario))
        if self._core.num_agents != 1:
            raise ValueError(
                f"scenario {os.fspath(scenario)!r}: env '{self._core.name}' has "
                f"{self._core.num_agents} agents: expected a single-agent env (use "
                f"rlnav.RlnavParallelEnv)"
            )
        self.scenario = os.fspath(scenario)
        self.observation_space = _box(self._core.observation_low, self._core.observation_high)
        self.action_space = _box(self._core.action_low, self._core.action_high)
        self.render_mode = render_mode
        self.render_size = render_size
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self._core.control_period)}
        self._core.recording = record or render_mode == "rgb_array"
        self._seeded = False

    @property
    def core(self) -> _rlnav.Env:
        """The C++ env (``rlnav._rlnav.Env``)."""
        return self._core

    @property
    def max_steps(self) -> int:
        """Control steps after which the env truncates an episode."""
        return self._core.max_steps

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        poses = _start_poses(self._core, options) if options else None
        if seed is None and not self._seeded:
            # A first reset without a seed draws one from np_random (seeded from entropy), as
            # Gymnasium's own envs do; later unseeded resets continue the env's own RNG.
            seed = int(self.np_random.integers(0, 2**63))
        result = self._core.reset(seed, poses)
        if seed is not None:
            self._seeded = True
        return result

    def step(self, action: np.ndarray) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict]:
        return self._core.step(action)

    def render(self) -> np.ndarray | None:
        """The episode so far drawn by render/ as an (H, W, 3) uint8 array (rgb_array mode)."""
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode (use 'rgb_array')")
            return None
        width, height = self.render_size
        return _rlnav.render_env(self._core, width, height)

    def episode_record(self) -> _rlnav.EpisodeRecord:
        """The episode recorded so far (needs ``record=True`` or ``render_mode='rgb_array'``)."""
        return self._core.record()

    def __reduce__(self):
        raise TypeError(
            "rlnav.RlnavEnv cannot be pickled: it holds a C++ simulation. Pickle a factory "
            "instead, e.g. rlnav.EnvFactory(scenario), and build the env where it runs."
        )


class EnvFactory:
    """A picklable callable that builds ``RlnavEnv(scenario, **kwargs)`` (for process-based
    vectorisation such as ``gymnasium.vector.AsyncVectorEnv([rlnav.EnvFactory("navigation")] * 4)``).
    """

    def __init__(self, scenario: str | os.PathLike = "navigation", **kwargs: Any) -> None:
        self.scenario = os.fspath(scenario)
        self.kwargs = kwargs

    def __call__(self) -> RlnavEnv:
        return RlnavEnv(self.scenario, **self.kwargs)

    def __repr__(self) -> str:
        return f"EnvFactory({self.scenario!r}, **{self.kwargs!r})"


def make(scenario: str | os.PathLike, **kwargs: Any) -> gymnasium.Env:
    """The env of any scenario file or built-in name through ``gymnasium.make`` (so with its
    wrappers and spec): ``gymnasium.make("rlnav/Scenario-v0", scenario=scenario, **kwargs)``."""
    return gymnasium.make("rlnav/Scenario-v0", scenario=os.fspath(scenario), **kwargs)
