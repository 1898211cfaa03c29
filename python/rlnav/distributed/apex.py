"""Ape-X-style SAC training on Ray: K collector actors step native vector envs with the latest
actor weights and stream their transitions to one learner on the driver, which pushes its weights
every M updates (docs/distributed.md, "Distributed experience collection").

Nothing native crosses Ray: the weights travel as the bytes of a ``.policy`` file and the
transitions as numpy arrays. Each collector builds the scenario's training env inside its process
(``rlnav._rlnav.SacCollector``); the learner is ``rlnav._rlnav.SacLearner`` (the scenario's SAC
agent and replay buffer).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import pathlib
import shutil
import time
from typing import Any, Callable, Sequence

from rlnav.distributed._cluster import ClusterError, WorkerError, connect
from rlnav.distributed.evaluate import _worker_error

#: Files of an Ape-X run directory (the names `rlnav train` gives them).
RUN_FILES = ("train_log.csv", "checkpoint.rlckpt", "best.policy", "summary.json")


def collector_seed(seed: int, index: int) -> int:
    """The seed of collector ``index`` of a run with ``seed``: its env i first resets with
    ``collector_seed + i``."""
    return ((seed << 20) + 1_000_003 * (index + 1)) % 2**64


class _CollectorWorker:
    """One Ray actor: a scenario's vector env and SAC exploration, built in the actor. A failure
    to build is kept and raised by every call, with the worker's own message."""

    def __init__(self, scenario: str, seed: int, num_envs: int, random_actions: int,
                 num_threads: int = 1) -> None:
        self._error: Exception | None = None
        self._version = -1
        try:
            from rlnav import _rlnav

            self._collector = _rlnav.SacCollector(scenario, seed, num_envs, random_actions,
                                                  num_threads)
        except Exception as e:  # raised again by setup() and collect()
            self._error = e

    def where(self) -> str:
        import ray

        node = ray.get_runtime_context().get_node_id()
        return f"worker {os.getpid()} on {ray.util.get_node_ip_address()}, node {node[:8]}"

    def setup(self) -> dict[str, Any]:
        import ray

        if self._error is not None:
            raise self._error
        return {"node": ray.get_runtime_context().get_node_id(), "pid": os.getpid()}

    def collect(self, weights: bytes | None, version: int, steps: int) -> dict[str, Any]:
        """Sets the actor to ``weights`` if ``version`` is new, steps every env ``steps`` times
        and returns the transitions (numpy arrays), the weights version that chose their actions
        and the CPU seconds spent."""
        if self._error is not None:
            raise self._error
        cpu = time.process_time()
        if weights is not None and version != self._version:
            self._collector.set_policy(weights)
            self._version = version
        out = self._collector.collect(steps)
        out["version"] = self._version
        out["cpu_seconds"] = time.process_time() - cpu
        return out


def _remote_collectors(scenario: str, seeds: Sequence[int], num_envs: int,
                       random_actions: Sequence[int], startup_timeout: float) -> list:
    """Starts one collector actor (1 CPU) per seed and waits until each has built its env: a
    scenario that fails on a worker is a WorkerError, too few CPUs a ClusterError."""
    import ray

    actor_class = ray.remote(_CollectorWorker).options(num_cpus=1, max_restarts=0,
                                                       scheduling_strategy="SPREAD")
    actors = [actor_class.remote(scenario, int(s), num_envs, int(r))
              for s, r in zip(seeds, random_actions)]
    try:
        setups = [a.setup.remote() for a in actors]
        ready, pending = ray.wait(setups, num_returns=len(setups), timeout=startup_timeout)
        for ref in ready:
            try:
                ray.get(ref)
            except Exception as e:
                raise _worker_error(e, f"scenario {scenario!r} failed to load on a collector",
                                    actors[setups.index(ref)]) from e
        if pending:
            raise ClusterError(
                f"{len(pending)} of {len(actors)} collector actors (1 CPU each) did not start "
                f"within {startup_timeout:g} s; the cluster has "
                f"{int(ray.cluster_resources().get('CPU', 0))} CPUs "
                f"({ray.available_resources().get('CPU', 0):g} free): pass fewer collectors or "
                f"free CPUs"
            )
    except BaseException:
        for a in actors:
            ray.kill(a)
        raise
    return actors


def _get(ref: Any, actor: Any, what: str) -> Any:
    import ray

    try:
        return ray.get(ref)
    except ray.exceptions.RayActorError as e:
        raise ClusterError(f"{what}: the collector actor died ({e})") from e
    except Exception as e:
        raise _worker_error(e, what, actor) from e


def collect(scenario: str | os.PathLike, policies: Sequence[bytes | None], steps: int, *,
            seed: int = 1, num_envs: int = 4, random_actions: int = 512,
            address: str | None = None, startup_timeout: float = 120.0,
            task_timeout: float = 600.0) -> list[dict[str, Any]]:
    """Runs one remote collector through ``policies`` (bytes of a SAC ``.policy`` file, or None
    to keep the current one): for each, ``steps`` steps of its ``num_envs`` envs. Returns one dict
    of numpy arrays per policy, as ``rlnav._rlnav.SacCollector(scenario, seed, num_envs,
    random_actions).collect(steps)`` after ``set_policy`` gives them in this process: the same
    seed and weights give the same transitions on any node (tested bit for bit)."""
    import ray

    connect(address)
    scenario = os.fspath(scenario)
    (actor,) = _remote_collectors(scenario, [seed], num_envs, [random_actions], startup_timeout)
    try:
        out = []
        for version, weights in enumerate(policies):
            ref = actor.collect.remote(weights, version, steps)
            ready, _ = ray.wait([ref], timeout=task_timeout)
            if not ready:
                raise ClusterError(f"no transitions from the collector within {task_timeout:g} s")
            result = _get(ref, actor, f"collecting on scenario {scenario!r}")
            for key in ("version", "cpu_seconds"):
                result.pop(key)
            out.append(result)
        return out
    finally:
        ray.kill(actor)


@dataclasses.dataclass
class ApexResult:
    """What :func:`train_apex` did."""

    directory: pathlib.Path      #: the run directory
    policy: pathlib.Path         #: the final policy (``<scenario>_sac.policy``)
    outcome: str                 #: threshold_reached, episode_limit, step_limit, wall_time_limit
    episodes: int                #: training episodes finished (over all collectors)
    env_steps: int               #: transitions received by the learner
    updates: int                 #: gradient updates run
    weight_pushes: int           #: new weights sent to the collectors
    seconds: float               #: wall seconds from the collectors' start to the end
    #: (episode, env steps, updates, seconds, score) of every evaluation
    eval_scores: list[tuple[int, int, int, float, float]]
    threshold_episode: int       #: episode whose evaluation reached the stop score (0: none)
    threshold_seconds: float     #: when it did (NaN: never)
    collector_cpu_seconds: float  #: CPU seconds the collectors spent, summed
    steps_per_collector: list[int]  #: transitions from each collector
    #: mean age of the transitions' weights, in pushes behind the learner's at arrival
    mean_weight_lag: float

    @property
    def env_steps_per_second(self) -> float:
        return self.env_steps / self.seconds if self.seconds > 0 else math.nan


def _write_json(path: pathlib.Path, data: dict[str, Any]) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    os.replace(tmp, path)


def _prepare(out: pathlib.Path, stem: str, force: bool) -> None:
    if out.exists() and not out.is_dir():
        raise FileExistsError(f"out: {os.fspath(out)!r} is not a directory")
    held = [n for n in (*RUN_FILES, f"{stem}.policy") if (out / n).exists()]
    if held and not force:
        raise FileExistsError(
            f"out: {os.fspath(out)!r} holds an earlier run ({', '.join(held)}; pass force=True)"
        )
    out.mkdir(parents=True, exist_ok=True)
    for name in held:
        (out / name).unlink()


def train_apex(
    scenario: str | os.PathLike,
    collectors: int = 2,
    *,
    out: str | os.PathLike,
    seed: int = 1,
    envs_per_collector: int = 4,
    steps_per_request: int = 32,
    push_every: int = 50,
    updates_per_step: float | None = 1.0,
    max_episodes: int | None = None,
    max_env_steps: int | None = None,
    max_seconds: float | None = None,
    stop_score: float | None = None,
    eval_every: int | None = None,
    batch_size: int | None = None,
    replay_capacity: int | None = None,
    update_threads: int = 1,
    force: bool = False,
    address: str | None = None,
    startup_timeout: float = 120.0,
    task_timeout: float = 600.0,
    on_progress: Callable[[dict[str, Any]], None] | None = None,
) -> ApexResult:
    """Trains the SAC agent of ``scenario`` with ``collectors`` Ray actors collecting experience.

    - Collector j (1 CPU) steps ``envs_per_collector`` copies of the scenario's training env
      (``rlnav train``'s env) with SAC's stochastic actions, ``steps_per_request`` steps per
      request, two requests in flight; its first transitions take uniform random actions, the
      scenario's ``training.warmup_actions`` (SPEC §7: 512) split over the collectors, so the run
      takes as many as ``rlnav train``.
    - The learner on the driver stores every transition, runs updates once its buffer holds a
      batch, and after every ``push_every`` updates sends its actor to the collectors (each
      request carries the newest weights). ``updates_per_step`` bounds the updates by the
      transitions received (1.0: one update per env step, as ``rlnav train``; the collectors are
      held back when more than two requests each ahead of it); None lets both run flat out.
    - Every ``eval_every`` training episodes (``training.eval_every``) the learner's actor runs the
      trainer's evaluation (``training.eval_episodes`` deterministic episodes); the run stops
      when it reaches ``stop_score`` (the scenario's: leader 1600), or at ``max_episodes`` (the
      scenario's ``training.max_episodes``), ``max_env_steps`` or ``max_seconds``.
    - ``out`` gets ``rlnav train``'s files, each written atomically: ``train_log.csv`` (every 10
      episodes and at the end; q0 is the critic's value of the episode's first state and action
      when the episode is logged), ``checkpoint.rlckpt`` (every ``training.checkpoint_every``
      episodes and at the end: agent, replay buffer and learner RNG, for ``rlnav train
      --warm-start``), ``best.policy``, ``<scenario>_sac.policy`` and ``summary.json``.
    - A scenario that does not load on the driver raises its ValueError; one that does not load
      on a collector is a :class:`WorkerError` with the worker's message; too few CPUs for the
      collectors within ``startup_timeout``, an unreachable ``address`` or no transitions for
      ``task_timeout`` s are a :class:`ClusterError`.

    The run is not reproducible bit for bit: which collector's transitions arrive first, and how
    many updates run between arrivals, depend on timing. Each collector's transitions are a
    function of its seed and the weights it was sent (:func:`collect`).
    """
    import numpy as np
    import ray

    from rlnav import _rlnav

    if collectors < 1:
        raise ValueError(f"collectors: expected >= 1, got {collectors}")
    for name, value in (("envs_per_collector", envs_per_collector),
                        ("steps_per_request", steps_per_request), ("push_every", push_every)):
        if value < 1:
            raise ValueError(f"{name}: expected >= 1, got {value}")
    if updates_per_step is not None and not updates_per_step > 0:
        raise ValueError(f"updates_per_step: expected > 0 or None, got {updates_per_step}")
    scenario = os.fspath(scenario)
    learner = _rlnav.SacLearner(scenario, seed, batch_size, replay_capacity, update_threads)
    settings = learner.settings
    stem = f"{settings['scenario']}_sac"
    out = pathlib.Path(out)
    _prepare(out, stem, force)
    stop_score = settings["stop_score"] if stop_score is None else float(stop_score)
    eval_every = settings["eval_every"] if eval_every is None else int(eval_every)
    max_episodes = settings["max_episodes"] if max_episodes is None else int(max_episodes)
    checkpoint_every = settings["checkpoint_every"]
    window = settings["average_window"]
    batch = settings["batch_size"]
    warmup = settings["warmup_actions"]

    connect(address)
    seeds = [collector_seed(seed, j) for j in range(collectors)]
    random_actions = [warmup // collectors + (1 if j < warmup % collectors else 0)
                      for j in range(collectors)]
    started = time.monotonic()
    actors = _remote_collectors(scenario, seeds, envs_per_collector, random_actions,
                                startup_timeout)
    per_request = steps_per_request * envs_per_collector
    rows: list[list[float]] = []
    eval_scores: list[tuple[int, int, int, float, float]] = []
    env_steps = 0
    steps_per_collector = [0] * collectors
    collector_cpu = 0.0
    lag_sum = 0.0
    since_push = 0
    pushes = 0
    version = 0
    weights_ref = ray.put(learner.policy_bytes())
    in_flight: dict[Any, int] = {}
    idle: list[int] = []
    losses = {"critic": [0.0, 0], "actor": [0.0, 0], "alpha": math.nan}
    best = -math.inf
    outcome = "episode_limit"
    threshold_episode, threshold_seconds = 0, math.nan

    def wall() -> float:
        return time.monotonic() - started

    def ahead() -> bool:
        """The collectors may not run further ahead of the learner."""
        if updates_per_step is None:
            return False
        queued = env_steps + per_request * len(in_flight)
        allowed = max(batch, warmup) + learner.updates / updates_per_step
        return queued >= allowed + 2 * collectors * per_request

    def submit(j: int) -> None:
        in_flight[actors[j].collect.remote(weights_ref, version, steps_per_request)] = j

    def write_log() -> None:
        if rows:
            _rlnav.write_training_log(rows, out / "train_log.csv")

    def log_episode(ret: float, length: int, q0: float) -> bool:
        """Logs one finished episode, evaluates when due; True when the stop score is reached."""
        nonlocal best, threshold_episode, threshold_seconds
        episode = len(rows) + 1
        recent = [r[2] for r in rows[-(window - 1):]] if window > 1 else []
        running = (ret + sum(recent)) / (1 + len(recent))
        critic = losses["critic"][0] / losses["critic"][1] if losses["critic"][1] else math.nan
        actor = losses["actor"][0] / losses["actor"][1] if losses["actor"][1] else math.nan
        losses["critic"], losses["actor"] = [0.0, 0], [0.0, 0]
        score = math.nan
        reached = False
        if eval_every > 0 and episode % eval_every == 0:
            score = learner.evaluate()
            eval_scores.append((episode, env_steps, learner.updates, wall(), score))
            if score > best:
                best = score
                learner.save_policy(out / "best.policy")
            if score >= stop_score:
                reached = True
                threshold_episode, threshold_seconds = episode, wall()
        rows.append([episode, length, ret, running, score, q0, critic, actor, losses["alpha"],
                     wall()])
        if checkpoint_every > 0 and episode % checkpoint_every == 0:
            learner.save_checkpoint(out / "checkpoint.rlckpt")
            write_log()
        elif episode % 10 == 0:
            write_log()
        if on_progress is not None:
            on_progress({"episode": episode, "reward": ret, "eval_score": score,
                         "env_steps": env_steps, "updates": learner.updates, "seconds": wall()})
        return reached

    try:
        for j in range(collectors):
            submit(j)
            submit(j)
        finished = False
        while not finished:
            # 1. Store what has arrived; block only when there is no update to run.
            can_update = learner.replay_size >= batch and (
                updates_per_step is None or learner.updates < updates_per_step * env_steps)
            if can_update:
                done = (ray.wait(list(in_flight), num_returns=len(in_flight), timeout=0)[0]
                        if in_flight else [])
            else:
                if not in_flight:  # nothing to wait for (not reached: ahead() is then False)
                    submit(idle.pop(0))
                done, _ = ray.wait(list(in_flight), num_returns=1, timeout=task_timeout)
                if not done:
                    raise ClusterError(
                        f"no transitions from any of the {collectors} collectors within "
                        f"{task_timeout:g} s")
            for ref in done:
                j = in_flight.pop(ref)
                t = _get(ref, actors[j], f"collector {j} on scenario {scenario!r}")
                learner.add(t["observations"], t["actions"], t["rewards"],
                            t["next_observations"], t["terminated"])
                n = len(t["rewards"])
                env_steps += n
                steps_per_collector[j] += n
                collector_cpu += t["cpu_seconds"]
                lag_sum += n * (version - max(t["version"], 0))
                q0 = (learner.q_values(t["episode_first_observations"],
                                       t["episode_first_actions"])
                      if len(t["episode_returns"]) else np.zeros(0))
                for ret, length, q in zip(t["episode_returns"], t["episode_lengths"], q0):
                    if log_episode(float(ret), int(length), float(q)):
                        outcome, finished = "threshold_reached", True
                        break
                    if len(rows) >= max_episodes:
                        outcome, finished = "episode_limit", True
                        break
                if finished:
                    break
                idle.append(j)
            if not finished and max_env_steps is not None and env_steps >= max_env_steps:
                outcome, finished = "step_limit", True
            if not finished and max_seconds is not None and wall() >= max_seconds:
                outcome, finished = "wall_time_limit", True
            if finished:
                break
            while idle and not ahead():
                submit(idle.pop(0))
            # 2. Updates, up to the next weight push.
            allowed = push_every - since_push
            if updates_per_step is not None:
                allowed = min(allowed, math.floor(updates_per_step * env_steps) - learner.updates)
            if learner.replay_size >= batch and allowed > 0:
                stats = learner.update(allowed)
                since_push += stats["updates"]
                if stats["updates"]:
                    losses["critic"][0] += stats["critic_loss"] * stats["updates"]
                    losses["critic"][1] += stats["updates"]
                    if not math.isnan(stats["actor_loss"]):
                        losses["actor"][0] += stats["actor_loss"] * stats["updates"]
                        losses["actor"][1] += stats["updates"]
                    losses["alpha"] = stats["alpha"]
                if since_push >= push_every:
                    version += 1
                    pushes += 1
                    since_push = 0
                    weights_ref = ray.put(learner.policy_bytes())
                while idle and not ahead():
                    submit(idle.pop(0))
    finally:
        for a in actors:
            ray.kill(a)
    seconds = wall()
    policy = out / f"{stem}.policy"
    learner.save_policy(policy)
    learner.save_checkpoint(out / "checkpoint.rlckpt")
    write_log()
    result = ApexResult(
        directory=out, policy=policy, outcome=outcome, episodes=len(rows), env_steps=env_steps,
        updates=learner.updates, weight_pushes=pushes, seconds=seconds, eval_scores=eval_scores,
        threshold_episode=threshold_episode, threshold_seconds=threshold_seconds,
        collector_cpu_seconds=collector_cpu, steps_per_collector=steps_per_collector,
        mean_weight_lag=lag_sum / env_steps if env_steps else math.nan)
    _write_json(out / "summary.json", {
        "scenario": settings["scenario"], "algorithm": "sac", "seed": seed, "outcome": outcome,
        "episodes": result.episodes, "steps": env_steps, "stop_score": stop_score,
        "last_eval_score": eval_scores[-1][4] if eval_scores else None,
        "threshold_episode": threshold_episode,
        "threshold_wall_time_s": None if math.isnan(threshold_seconds) else threshold_seconds,
        "wall_time_s": seconds, "batch_size": batch, "updates": learner.updates,
        "collectors": collectors, "envs_per_collector": envs_per_collector,
        "steps_per_request": steps_per_request, "push_every": push_every,
        "updates_per_step": updates_per_step, "weight_pushes": pushes,
        "env_steps_per_s": result.env_steps_per_second,
        "steps_per_collector": steps_per_collector, "mean_weight_lag": result.mean_weight_lag,
        "load_average_at_end": " ".join(f"{x:.2f}" for x in os.getloadavg()),
        "model": os.fspath(policy),
    })
    return result
