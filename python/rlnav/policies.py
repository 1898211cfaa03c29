"""Trained policies and the frozen encoder from Python, and the evaluation protocol of
``rlnav eval`` (Tables 5.1-5.3) over the Gymnasium env."""

from __future__ import annotations

import os
from typing import Any

from rlnav import _rlnav
from rlnav.env import RlnavEnv

Policy = _rlnav.Policy
Encoder = _rlnav.Encoder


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
) -> list[_rlnav.EpisodeRecord]:
    """Runs the scenario's evaluation protocol with ``policy`` (anything with ``act(obs)``)
    and returns one record per
    episode: episode i is reset with the scenario's seed i and, if the scenario lists starts,
    from start i (as ``rlnav eval``). ``episodes`` defaults to the scenario's count."""
    env = RlnavEnv(scenario, record=True)
    seeds = env.core.evaluation_seeds
    starts = env.core.evaluation_starts
    count = len(seeds) if episodes is None else episodes
    if not 1 <= count <= len(seeds):
        raise ValueError(f"episodes: expected 1..{len(seeds)}, got {count}")
    records = []
    for i in range(count):
        options = {"start": starts[i]} if starts else None
        obs, _ = env.reset(seed=seeds[i], options=options)
        while True:
            obs, _, terminated, truncated, _ = env.step(policy.act(obs))
            if terminated or truncated:
                break
        records.append(env.episode_record())
    return records


def evaluate(
    scenario: str | os.PathLike,
    policy: Any,
    episodes: int | None = None,
) -> dict[str, Any]:
    """The metrics (``metrics.json`` keys: success_rate, reward_mean, settling_time_mean, ...) of
    ``policy`` on the scenario's evaluation protocol: the same numbers ``rlnav eval`` gives.
    ``policy`` is a policy file or name, or any object with ``act(obs) -> action`` (e.g. a
    Stable-Baselines3 model behind an adapter, examples/python/sb3_sac_navigation.py)."""
    if isinstance(policy, (str, os.PathLike)):
        policy = load_policy(policy)
    return _rlnav.aggregate_metrics(run_episodes(scenario, policy, episodes))
