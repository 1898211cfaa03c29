"""Trained policies and the frozen encoder from Python, and the evaluation protocol of
``rlnav eval`` (Tables 5.1-5.3) over the Gymnasium env."""

from __future__ import annotations

import os
from typing import Any, Sequence

from rlnav import _rlnav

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
        if isinstance(agent, str):
            if agent not in self._agents:
                raise ValueError(f"agent: {agent!r} is not an agent of the env "
                                 f"(agents: {self._agents})")
            index = self._agents.index(agent)
        else:
            index = int(agent)
        return self._shield.filter(index, observation, action)

    def reset(self) -> None:
        self._shield.reset()

    @property
    def interventions(self) -> int:
        """Actions replaced since the shield was made."""
        return self._shield.interventions


def load_policy(path: str | os.PathLike) -> _rlnav.Policy:
    """A ``.policy`` file (``rlnav train``), or the name of a shipped one such as
    ``"navigation_sac.policy"`` (:func:`rlnav.model_directory`). ``act(obs)`` gives the
    deterministic action, ``act_batch(obs)`` one per row. A classical controller (go-to-goal,
    apf, dwa, follow, random) is no file: :func:`evaluate` and :func:`run_episodes` take it by
    name. Raises ValueError naming where the file was looked for."""
    name = os.fspath(path)
    try:
        return _rlnav.Policy(name)
    except ValueError as e:
        if not _is_controller(name):
            raise
        raise ValueError(
            f"load_policy: {name!r} is the name of a classical controller, not a policy file: "
            f"a controller has no file to load (it acts on the env's edge reading, which "
            f"Policy.act(obs) is not given); pass its name as the policy of rlnav.evaluate or "
            f"rlnav.run_episodes, e.g. rlnav.evaluate(scenario, {name!r}) (controllers: "
            f"{_rlnav.controller_names()}). No policy file {name!r} either: {e}"
        ) from e


def _is_controller(name: str) -> bool:
    """Whether the run layer takes `name` as a controller (its ResolvePolicySource)."""
    try:
        return _rlnav.policy_source(name)[1] is None
    except ValueError:
        return False


def load_encoder(path: str | os.PathLike = "encoder.rlnn") -> _rlnav.Encoder:
    """The frozen LSTM obstacle encoder of a model file (default: the shipped one).
    ``encode(edges)`` maps (10, 3) edge rows, or (B, 10, 3), to z (16,) or (B, 16)."""
    return _rlnav.Encoder(os.fspath(path))


def run_episodes(
    scenario: str | os.PathLike,
    policy: Any,
    episodes: int | None = None,
    shield: bool | None = None,
    seeds: int | Sequence[int] | None = None,
) -> list[_rlnav.EpisodeRecord]:
    """Runs ``rlnav eval``'s episodes of ``policy`` on the scenario through the library's run
    layer (the runner of ``rlnav run`` and ``rlnav eval``) and returns one record per episode.

    - ``episodes`` and ``seeds`` None: the scenario's evaluation protocol (its starts and seeds;
      ``rlnav eval SCENARIO``). ``episodes=N``: N episodes from drawn starts reset with the
      scenario's seeds (``rlnav eval SCENARIO --episodes N``). ``seeds``: an int is the first
      seed (episode i gets seeds + i, with ``episodes``), a sequence one seed per episode, each
      from a drawn start.
    - ``policy``: a policy file or the name of a shipped model, a controller name (go-to-goal,
      apf, dwa, follow, random), an :class:`rlnav.Policy`, or any object with ``act(obs) -> action``
      (e.g. a Stable-Baselines3 model behind an adapter); a list gives one per agent
      (as ``rlnav run --policy``).
    - ``shield``: None uses the scenario's follower shield if it has one (as ``rlnav eval``),
      False runs the policy alone (``rlnav eval --no-shield``), True requires the shield."""
    runner = _runner(scenario, policy, shield)
    return [runner.run(seed, start) for seed, start in runner.plan(episodes, seeds)]


def _runner(scenario: str | os.PathLike, policy: Any, shield: bool | None) -> Any:
    if shield is not None and not isinstance(shield, bool):
        raise TypeError(f"shield: expected None, True or False, got {shield!r}")
    policies = list(policy) if isinstance(policy, list) else [policy]
    return _rlnav.ScenarioRunner(os.fspath(scenario), policies, shield)


def evaluate(
    scenario: str | os.PathLike,
    policy: Any,
    episodes: int | None = None,
    shield: bool | None = None,
    seeds: int | Sequence[int] | None = None,
) -> dict[str, Any]:
    """The metrics (``metrics.json`` keys: success_rate, reward_mean, settling_time_mean, ...) of
    ``policy`` on the scenario's evaluation protocol (:func:`run_episodes`): the numbers ``rlnav
    eval`` gives for the same arguments (with the scenario's follower shield unless
    ``shield=False``, as ``rlnav eval --no-shield``)."""
    return _rlnav.aggregate_metrics(run_episodes(scenario, policy, episodes, shield, seeds))
