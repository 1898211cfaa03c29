"""Any rlnav env as a PettingZoo ``ParallelEnv``: the formation env's followers (a policy-driven
leader and K learned followers), its leader and followers (``leader_agent: true``, e.g.
``triangle_leader_agent``), or a single-agent env as one agent."""

from __future__ import annotations

import os
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from pettingzoo import ParallelEnv

from rlnav import _rlnav
from rlnav.env import _box, _start_poses


class RlnavParallelEnv(ParallelEnv):
    """A scenario's env in PettingZoo's parallel API (default ``triangle_near_slots``).

    The agents are the env's agent robots, named as in the world, in agent order: ``follower_1``,
    ``follower_2`` in ``formation``, whose leader the scenario's leader policy drives inside the
    env; ``leader``, ``follower_1``, ``follower_2`` when the scenario's ``leader_agent`` is true
    (``triangle_leader_agent``), the leader observing (6 + 16 values, Eq. 3.6) and rewarded as in
    the leader env; ``robot``, ``leader`` or ``follower`` for a single-agent env. Each follower
    observes and is rewarded as in the follower env for its own slot (26 values). Each agent's
    spaces are its own (``observation_space(agent)``). An agent that is done (terminated or
    truncated) leaves
    ``agents``; the episode ends when every agent is done. ``infos[agent]`` holds the agent's
    reward terms, ``d_min``, ``d_goal``, ``reason``, ``time``, ``step`` and
    ``formation_success`` (the episode is over and every agent ended with success). Spaces are
    made once per agent. ``reset`` takes ``options={"poses": [...]}`` (one pose per world
    robot) and ignores other keys (PettingZoo's API test passes some). ``record=True`` records
    every episode (:meth:`episode_record`). Driven through ``rlnav::EnvBase`` alone.
    """

    metadata = {"name": "rlnav_parallel_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(self, scenario: str | os.PathLike = "triangle_near_slots", record: bool = False):
        self._core = _rlnav.Env(os.fspath(scenario))
        self._core.recording = record
        self.scenario = os.fspath(scenario)
        robots = sorted((r for r in self._core.robots if r["agent"] >= 0), key=lambda r: r["agent"])
        self.possible_agents = [r["name"] for r in robots]
        self._index = {agent: i for i, agent in enumerate(self.possible_agents)}
        alow, ahigh = self._core.action_low, self._core.action_high
        self.observation_spaces = {
            a: _box(low, high) for a, (low, high) in zip(self.possible_agents,
                                                         self._core.observation_spaces)}
        self.action_spaces = {a: _box(alow, ahigh) for a in self.possible_agents}
        self.agents: list[str] = []
        self.render_mode = None
        self._actions = np.zeros((len(self.possible_agents), len(alow)))
        self._np_random: np.random.Generator | None = None
        self._seeded = False

    @property
    def core(self) -> _rlnav.Env:
        """The C++ env (``rlnav._rlnav.Env``)."""
        return self._core

    @property
    def max_steps(self) -> int:
        """Control steps after which every agent is truncated."""
        return self._core.max_steps

    @property
    def evaluation_seeds(self) -> list[int]:
        """The reset seed of each evaluation episode of the scenario (as ``rlnav run`` uses)."""
        return self._core.evaluation_seeds

    def observation_space(self, agent: str) -> spaces.Box:
        return self.observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Box:
        return self.action_spaces[agent]

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        poses = _start_poses(self._core, {"poses": options["poses"]}) \
            if options and "poses" in options else None
        if seed is not None:
            self._np_random, _ = seeding.np_random(seed)
        elif not self._seeded:
            # A first reset without a seed draws one from an entropy-seeded generator.
            if self._np_random is None:
                self._np_random, _ = seeding.np_random()
            seed = int(self._np_random.integers(0, 2**63))
        observations, infos = self._core.reset_agents(seed, poses)
        if seed is not None:
            self._seeded = True
        self.agents = list(self.possible_agents)
        for info in infos:
            info["formation_success"] = False
        return dict(zip(self.agents, observations)), dict(zip(self.agents, infos))

    def step(self, actions: dict[str, np.ndarray]):
        if not self.agents:
            raise RuntimeError("step: the episode has ended (every agent is done); call reset()")
        if not isinstance(actions, dict):
            raise TypeError(
                f"actions: expected a dict {{agent name: action}} of the live agents "
                f"{self.agents}, got {type(actions).__name__}"
            )
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"actions: expected an action for every live agent, missing {missing}")
        extra = [a for a in actions if a not in self.agents]
        if extra:
            raise ValueError(f"actions: {extra} are not live agents (live: {self.agents})")
        self._actions[:] = 0.0  # a done agent's row is ignored by the env
        for agent, action in actions.items():
            a = np.asarray(action, dtype=np.float64)
            if a.shape != self._actions.shape[1:]:
                raise ValueError(
                    f"actions[{agent!r}]: expected shape {self._actions.shape[1:]}, got {a.shape}"
                )
            self._actions[self._index[agent]] = a
        obs, rewards, terminated, truncated, infos = self._core.step_agents(self._actions)
        over = all(t or u for t, u in zip(terminated, truncated))
        success = over and all(info["reason"] == "success" for info in infos)
        live = self.agents
        out = (
            {a: obs[self._index[a]] for a in live},
            {a: rewards[self._index[a]] for a in live},
            {a: terminated[self._index[a]] for a in live},
            {a: truncated[self._index[a]] for a in live},
            {a: {**infos[self._index[a]], "formation_success": success} for a in live},
        )
        self.agents = [a for a in live if not (terminated[self._index[a]] or truncated[self._index[a]])]
        return out

    def episode_record(self) -> _rlnav.EpisodeRecord:
        """The episode recorded so far (needs ``record=True``)."""
        return self._core.record()

    def render(self) -> None:
        return None

    def close(self) -> None:
        pass

    def __reduce__(self):
        raise TypeError(
            "rlnav.RlnavParallelEnv cannot be pickled: it holds a C++ simulation. Pickle the "
            "scenario name and build the env where it runs."
        )


#: The formation env's name for the same class.
FormationParallelEnv = RlnavParallelEnv
