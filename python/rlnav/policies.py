"""Trained policies and the frozen encoder from Python, and the evaluation protocol of
``rlnav eval`` (Tables 5.1-5.3) over the Gymnasium env."""

from __future__ import annotations

import os
from typing import Any

from rlnav import _rlnav
from rlnav.env import RlnavEnv

Policy = _rlnav.Policy
Encoder = _rlnav.Encoder


class FollowerShield:
    """The scenario's follower shield (its ``follower_shield``: ``agents::ContactShield``, the
    safety layer ``rlnav run`` and ``rlnav eval`` put around every follower's policy) for a
    policy acting in Python. ``filter(agent, observation, action)`` returns the action to send:
    the policy's, or a safe replacement. ``env`` is an ``RlnavEnv``, an ``RlnavParallelEnv`` (or
    either behind wrappers); ``agent`` is an index or a PettingZoo agent name. Call ``reset()``
    after every env reset and ``filter`` once per step for every follower, in agent order (the
    followers of a formation share their planned paths). Raises ValueError if the scenario has
    no follower shield."""

    def __init__(self, env: Any):
        base = getattr(env, "unwrapped", env)
        self._shield = _rlnav.FollowerShield(getattr(base, "core", base))
        self._agents = list(getattr(base, "possible_agents", []))

    def filter(self, agent: int | str, observation: Any, action: Any):
        index = self._agents.index(agent) if isinstance(agent, str) else int(agent)
        return self._shield.filter(index, observation, action)

    def reset(self) -> None:
        self._shield.reset()

    @property
    def interventions(self) -> int:
        """Actions replaced since the shield was made."""
        return self._shield.interventions


def load_policy(path: str | os.PathLike) -> _rlnav.Policy:
    """A ``.policy`` file (``rlnav train``), or the name of a shipped one such as
    ``"navigation_sac.policy"``. ``act(obs)`` gives the deterministic action, ``act_batch(obs)``
    one per row."""
    return _rlnav.Policy(os.fspath(path))


def load_encoder(path: str | os.PathLike = "encoder.rlnn") -> _rlnav.Encoder:
    """The frozen LSTM obstacle encoder of a model file (default: the shipped one).
    ``encode(edges)`` maps (10, 3) edge rows, or (B, 10, 3), to z (16,) or (B, 16)."""
    return _rlnav.Encoder(os.fspath(path))


def run_episodes(
    scenario: str | os.PathLike,
    policy: Any,
    episodes: int | None = None,
    shield: bool | None = None,
) -> list[_rlnav.EpisodeRecord]:
    """Runs the scenario's evaluation protocol with ``policy`` (anything with ``act(obs)``)
    and returns one record per
    episode: episode i is reset with the scenario's seed i and, if the scenario lists starts,
    from start i (as ``rlnav eval``). ``episodes`` defaults to the scenario's count. ``shield``:
    None uses the scenario's follower shield if it has one (as ``rlnav eval``), False runs the
    policy alone (``rlnav eval --no-shield``), True requires the shield."""
    env = RlnavEnv(scenario, record=True)
    if shield is None:
        shield = env.core.has_follower_shield
    guard = FollowerShield(env) if shield else None
    seeds = env.core.evaluation_seeds
    starts = env.core.evaluation_starts
    count = len(seeds) if episodes is None else episodes
    if not 1 <= count <= len(seeds):
        raise ValueError(f"episodes: expected 1..{len(seeds)}, got {count}")
    records = []
    for i in range(count):
        options = {"start": starts[i]} if starts else None
        obs, _ = env.reset(seed=seeds[i], options=options)
        if guard is not None:
            guard.reset()
        while True:
            action = policy.act(obs)
            if guard is not None:
                action = guard.filter(0, obs, action)
            obs, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                break
        records.append(env.episode_record())
    return records


def evaluate(
    scenario: str | os.PathLike,
    policy: Any,
    episodes: int | None = None,
    shield: bool | None = None,
) -> dict[str, Any]:
    """The metrics (``metrics.json`` keys: success_rate, reward_mean, settling_time_mean, ...) of
    ``policy`` on the scenario's evaluation protocol: the same numbers ``rlnav eval`` gives (with
    the scenario's follower shield unless ``shield=False``, as ``rlnav eval --no-shield``).
    ``policy`` is a policy file or name, or any object with ``act(obs) -> action`` (e.g. a
    Stable-Baselines3 model behind an adapter, examples/python/sb3_sac_navigation.py)."""
    if isinstance(policy, (str, os.PathLike)):
        policy = load_policy(policy)
    return _rlnav.aggregate_metrics(run_episodes(scenario, policy, episodes, shield))
