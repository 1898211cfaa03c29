"""Ape-X-style SAC training on Ray: K collector actors step native vector envs with the latest
actor weights and stream their transitions to one learner on the driver, which pushes its weights
every M updates (docs/distributed.md, "Distributed experience collection").

Nothing native crosses Ray: the weights travel as the bytes of a ``.policy`` file and the
transitions as numpy arrays. Each collector builds the scenario's training env inside its process
(``rlnav._rlnav.SacCollector``); the learner is ``rlnav._rlnav.SacLearner`` (the scenario's SAC
agent and replay buffer). A run continues from its checkpoint with ``train_apex(resume=True)``,
and a collector whose process or node dies is replaced (docs/distributed.md, "Resume",
"Collector restarts").
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import os
import pathlib
import time
from typing import Any, Callable, Sequence

from rlnav.distributed._cluster import (
    ClusterError,
    DistributedError,
    WorkerError,
    connect,
    worker_description,
)
from rlnav.distributed.evaluate import _worker_error

#: The state file beside checkpoint.rlckpt: what a resumed run needs besides the learner.
STATE_FILE = "apex_state.json"

#: Files of an Ape-X run directory (the names `rlnav train` gives them, and the state file).
RUN_FILES = ("train_log.csv", "checkpoint.rlckpt", STATE_FILE, "best.policy", "summary.json")

_STATE_FORMAT = "rlnav-apex-state"
_STATE_VERSION = 1


def collector_seed(seed: int, index: int, resume: int = 0, restart: int = 0) -> int:
    """The seed of collector ``index`` of a run with ``seed``: its env i first resets with
    ``collector_seed + i``. ``resume`` counts the run's resumes (0: its first call) and
    ``restart`` is the run's collector restart count when a collector was started in place of a
    dead one (0: at the start of a call); a resumed or restarted collector gets a seed of its
    own, so that it does not replay the episodes collected before. The rule is the library's
    (``agents::CollectorSeed``)."""
    from rlnav import _rlnav

    return _rlnav.collector_seed(seed % 2**64, index, resume, restart)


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
        """Which process on which machine this actor is, for error messages."""
        return worker_description()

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
                       random_actions: Sequence[int], startup_timeout: float
                       ) -> tuple[list, list[dict[str, Any]]]:
    """Starts one collector actor (1 CPU) per seed and waits until each has built its env: a
    scenario that fails on a worker is a WorkerError, too few CPUs a ClusterError. Returns the
    actors and where each runs ({"node", "pid"}). Ray does not restart them (max_restarts=0):
    train_apex starts a replacement of its own, with a new seed."""
    import ray

    actor_class = ray.remote(_CollectorWorker).options(num_cpus=1, max_restarts=0,
                                                       scheduling_strategy="SPREAD")
    actors = [actor_class.remote(scenario, int(s), num_envs, int(r))
              for s, r in zip(seeds, random_actions)]
    where: list[dict[str, Any]] = []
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
        where = ray.get(setups)
    except BaseException:
        for a in actors:
            ray.kill(a)
        raise
    return actors, where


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
    (actor,), _ = _remote_collectors(scenario, [seed], num_envs, [random_actions],
                                     startup_timeout)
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
    """What :func:`train_apex` did (over the whole run, earlier calls of a resumed run
    included)."""

    directory: pathlib.Path      #: the run directory
    policy: pathlib.Path         #: the final policy (``<scenario>_sac.policy``)
    outcome: str                 #: threshold_reached, episode_limit, step_limit, wall_time_limit
    episodes: int                #: training episodes finished (over all collectors)
    env_steps: int               #: transitions received by the learner
    updates: int                 #: gradient updates run
    weight_pushes: int           #: new weights sent to the collectors
    #: wall seconds from the collectors' start to the end (summed over the run's calls)
    seconds: float
    #: (episode, env steps, updates, seconds, score) of every evaluation
    eval_scores: list[tuple[int, int, int, float, float]]
    threshold_episode: int       #: episode whose evaluation reached the stop score (0: none)
    threshold_seconds: float     #: when it did (NaN: never)
    collector_cpu_seconds: float  #: CPU seconds the collectors spent, summed
    steps_per_collector: list[int]  #: transitions from each collector index
    #: mean age of the transitions' weights, in pushes behind the learner's at arrival
    mean_weight_lag: float
    resumes: int = 0             #: earlier calls this run continued (resume=True)
    #: collectors started in place of dead ones, over the run (this call's: restarts_this_call)
    collector_restarts: int = 0
    restarts_this_call: int = 0

    @property
    def env_steps_per_second(self) -> float:
        return self.env_steps / self.seconds if self.seconds > 0 else math.nan


def _write_json(path: pathlib.Path, data: dict[str, Any]) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    os.replace(tmp, path)


def _finite(x: float) -> float | None:
    """A float for JSON: None for NaN and the infinities."""
    return float(x) if math.isfinite(x) else None


def _prepare(out: pathlib.Path, stem: str, force: bool) -> None:
    if out.exists() and not out.is_dir():
        raise FileExistsError(f"out: {os.fspath(out)!r} is not a directory")
    held = [n for n in (*RUN_FILES, f"{stem}.policy") if (out / n).exists()]
    if held and not force:
        raise FileExistsError(
            f"out: {os.fspath(out)!r} holds an earlier run ({', '.join(held)}; pass force=True "
            f"to replace it, or resume=True to continue it)"
        )
    out.mkdir(parents=True, exist_ok=True)
    for name in held:
        (out / name).unlink()


def _read_log(path: pathlib.Path) -> list[list[float]]:
    """The rows of a train_log.csv, read by the library (NaN for an empty cell)."""
    from rlnav import _rlnav

    return _rlnav.read_training_log(os.fspath(path))


def _same_row(a: Sequence[float], b: Sequence[float | None]) -> bool:
    return len(a) == len(b) and all(
        (y is None and math.isnan(x)) or (y is not None and x == y) for x, y in zip(a, b))


def _load_run(out: pathlib.Path, learner: Any, scenario_name: str, seed: int
              ) -> tuple[dict[str, Any], int, list[list[float]], bytes | None]:
    """For resume=True: restores the learner from out's checkpoint and returns the state of the
    same generation, the newest generation number in the state file, the log rows up to the
    checkpoint and the best policy's bytes."""
    where = os.fspath(out)
    checkpoint, state_path = out / "checkpoint.rlckpt", out / STATE_FILE
    if not checkpoint.exists() and not state_path.exists():
        raise FileNotFoundError(
            f"resume: {where!r} holds no train_apex run to resume (no checkpoint.rlckpt and no "
            f"{STATE_FILE}); start one with resume=False")
    if not state_path.exists():
        raise FileNotFoundError(
            f"resume: {where!r} holds checkpoint.rlckpt but no {STATE_FILE}: not a resumable "
            f"train_apex run (an `rlnav train` checkpoint resumes with `rlnav train --resume`; a "
            f"train_apex checkpoint without its state file can only warm-start `rlnav train`)")
    if not checkpoint.exists():
        raise FileNotFoundError(f"resume: {where!r} holds {STATE_FILE} but no checkpoint.rlckpt")
    state = json.loads(state_path.read_text())
    if state.get("format") != _STATE_FORMAT or state.get("version") != _STATE_VERSION:
        raise ValueError(f"resume: {os.fspath(state_path)!r} is not a train_apex state file "
                         f"(format {_STATE_FORMAT!r} version {_STATE_VERSION})")
    saved = state["current"]
    if (saved["scenario"], saved["seed"]) != (scenario_name, seed):
        raise ValueError(
            f"resume: {where!r} holds a run of scenario {saved['scenario']!r} with seed "
            f"{saved['seed']}, not of scenario {scenario_name!r} with seed {seed} (this call's): "
            f"resume with the same scenario and seed, or give another out")
    extras = learner.load_checkpoint(checkpoint)
    generation = int(extras.get("generation", b"-1"))
    # The state is written before the checkpoint: a crash between the two leaves a state one
    # generation ahead, whose previous generation is the checkpoint's.
    run = next((g for g in (state["current"], state.get("previous"))
                if g is not None and g["generation"] == generation), None)
    generations = [g["generation"] for g in (state["current"], state.get("previous")) if g]
    if run is None:
        raise ValueError(
            f"resume: {os.fspath(checkpoint)!r} is of generation {generation}, "
            f"{os.fspath(state_path)!r} holds generations {generations}: they are not of one "
            f"checkpoint (copied from another run?); the run cannot be resumed")
    if run["updates"] != learner.updates:
        raise ValueError(f"resume: {os.fspath(checkpoint)!r} has {learner.updates} updates, its "
                         f"state {run['updates']}")
    episodes = run["episodes"]
    rows = _read_log(out / "train_log.csv") if episodes else []
    if (len(rows) < episodes or [int(r[0]) for r in rows[:episodes]] != list(
            range(1, episodes + 1)) or (episodes and not _same_row(rows[episodes - 1],
                                                                  run["last_row"]))):
        raise ValueError(
            f"resume: {os.fspath(out / 'train_log.csv')!r} does not hold the {episodes} episodes "
            f"of the checkpoint (episodes 1-{episodes}, the last as the state file has it)")
    best_policy = extras.get("best_policy")
    return run, max(generations), rows[:episodes], best_policy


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
    resume: bool = False,
    max_collector_restarts: int = 3,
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
      scenario's ``training.max_episodes``), ``max_env_steps`` or ``max_seconds``; each counts
      the whole run, earlier calls of a resumed run included.
    - ``out`` gets ``rlnav train``'s files, each written atomically: ``train_log.csv`` (every 10
      episodes and at each checkpoint; q0 is the critic's value of the episode's first state and
      action when the episode is logged), ``checkpoint.rlckpt`` (every
      ``training.checkpoint_every`` episodes, at the end, and before a ClusterError or
      WorkerError of the loop is raised: agent, replay buffer, learner RNG and update count, and
      the best policy; ``rlnav train --warm-start`` starts from it too), ``apex_state.json``
      beside it (the run's counts, evaluations, best score and wall time), ``best.policy``,
      ``<scenario>_sac.policy`` and ``summary.json``. An ``out`` holding a run is refused unless
      ``force`` (replace it) or ``resume``.
    - ``resume=True`` continues the run in ``out`` from its checkpoint: its episode numbering,
      log rows, evaluations, best score and ``best.policy``, env steps, updates, weight pushes
      and wall time go on from there, the warm-up's random actions are not taken again, and the
      collectors get new seeds (:func:`collector_seed` of the resume count), so no episode is
      replayed. What happened after the checkpoint (episodes, log rows, a later ``best.policy``)
      is lost. Nothing to resume, or a run of another scenario or seed, is an error naming both.
      The number of collectors and the other arguments may change.
    - A collector whose process or node dies (Ray's RayActorError, or its result lost with the
      node) is replaced by a new actor with a new seed, up to ``max_collector_restarts`` times in
      this call; its episode in progress and its requests in flight are lost (what the learner
      had received stays in the buffer). One more death is a :class:`ClusterError` saying how
      many restarts were made.
    - A scenario that does not load on the driver raises its ValueError; one that does not load
      on a collector is a :class:`WorkerError` with the worker's message; too few CPUs for the
      collectors within ``startup_timeout``, an unreachable ``address`` or no transitions for
      ``task_timeout`` s are a :class:`ClusterError`.
    - ``on_progress`` is called after every episode with a dict: episode, reward, eval_score,
      env_steps, updates, seconds, collector_restarts and collectors (index, node and pid of each
      live collector).

    The run is not reproducible bit for bit, and a resumed run does not equal an uninterrupted
    one: which collector's transitions arrive first, and how many updates run between arrivals,
    depend on timing, and the collectors' env and RNG states are not in the checkpoint (a
    resumed run's collectors start new episodes with new seeds). Each collector's transitions
    are a function of its seed and the weights it was sent (:func:`collect`).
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
    if max_collector_restarts < 0:
        raise ValueError(f"max_collector_restarts: expected >= 0, got {max_collector_restarts}")
    if force and resume:
        raise ValueError("force=True replaces the run in out, resume=True continues it: pass one")
    scenario = os.fspath(scenario)
    learner = _rlnav.SacLearner(scenario, seed, batch_size, replay_capacity, update_threads)
    settings = learner.settings
    stem = f"{settings['scenario']}_sac"
    out = pathlib.Path(out)
    if resume:
        run, generation, rows, best_bytes = _load_run(out, learner, settings["scenario"], seed)
    else:
        _prepare(out, stem, force)
        run, generation, rows, best_bytes = None, 0, [], None
    stop_score = settings["stop_score"] if stop_score is None else float(stop_score)
    eval_every = settings["eval_every"] if eval_every is None else int(eval_every)
    max_episodes = settings["max_episodes"] if max_episodes is None else int(max_episodes)
    checkpoint_every = settings["checkpoint_every"]
    window = settings["average_window"]
    batch = settings["batch_size"]
    warmup = settings["warmup_actions"]

    # The run so far (a resumed run's from its state file), and this call's bookkeeping.
    eval_scores: list[tuple[int, int, int, float, float]] = []
    env_steps = 0
    steps_per_collector = [0] * collectors
    collector_cpu = 0.0
    lag_sum = 0.0
    since_push = 0
    pushes = 0
    losses: dict[str, Any] = {"critic": [0.0, 0], "actor": [0.0, 0], "alpha": math.nan}
    best = -math.inf
    threshold_episode, threshold_seconds = 0, math.nan
    prior_seconds = 0.0
    resumes = 0
    restarts_before = 0  # over the run's earlier calls
    restart_log: list[dict[str, Any]] = []
    if run is not None:
        eval_scores = [(*e[:4], math.nan if e[4] is None else e[4]) for e in run["eval_scores"]]
        env_steps = run["env_steps"]
        steps_per_collector = run["steps_per_collector"] + [0] * max(
            0, collectors - len(run["steps_per_collector"]))
        collector_cpu = run["collector_cpu_seconds"]
        lag_sum = run["lag_sum"]
        since_push = run["since_push"]
        pushes = run["weight_pushes"]
        critic, actor, alpha = run["losses"]
        losses = {"critic": list(critic), "actor": list(actor),
                  "alpha": math.nan if alpha is None else alpha}
        best = -math.inf if run["best"] is None else run["best"]
        threshold_episode = run["threshold_episode"]
        threshold_seconds = (math.nan if run["threshold_seconds"] is None
                             else run["threshold_seconds"])
        prior_seconds = run["seconds"]
        resumes = run["resumes"] + 1
        restarts_before = run["collector_restarts"]
        restart_log = list(run["restarts"])  # run stays the checkpoint's (previous_state)
        # What followed the checkpoint is gone: the log and best.policy are the checkpoint's.
        if rows:
            _rlnav.write_training_log(rows, out / "train_log.csv")
        elif (out / "train_log.csv").exists():
            (out / "train_log.csv").unlink()
        if best_bytes is None:
            (out / "best.policy").unlink(missing_ok=True)
        elif not (out / "best.policy").is_file() or (
                (out / "best.policy").read_bytes() != best_bytes):
            tmp = out / f".best.policy.{os.getpid()}.tmp"
            tmp.write_bytes(best_bytes)
            os.replace(tmp, out / "best.policy")
    random_left = max(0, warmup - env_steps)  # none after a resume past the warm-up
    random_actions = [random_left // collectors + (1 if j < random_left % collectors else 0)
                      for j in range(collectors)]
    version = pushes
    restarts = 0  # this call's
    previous_state = run
    checkpoint_path, state_path = out / "checkpoint.rlckpt", out / STATE_FILE

    def wall() -> float:
        return prior_seconds + time.monotonic() - started

    def write_log() -> None:
        if rows:
            _rlnav.write_training_log(rows, out / "train_log.csv")

    def write_checkpoint() -> None:
        """The log, then the state (keeping the previous generation's), then the checkpoint: a
        crash between any two leaves a checkpoint whose state is in the state file."""
        nonlocal generation, previous_state
        generation += 1
        write_log()
        current = copy.deepcopy({  # not the lists that go on changing
            "generation": generation, "scenario": settings["scenario"], "seed": seed,
            "episodes": len(rows), "last_row": [_finite(x) for x in rows[-1]] if rows else None,
            "env_steps": env_steps, "updates": learner.updates, "weight_pushes": pushes,
            "since_push": since_push, "seconds": wall(),
            "eval_scores": [[*e[:4], _finite(e[4])] for e in eval_scores],
            "best": _finite(best), "threshold_episode": threshold_episode,
            "threshold_seconds": _finite(threshold_seconds),
            "steps_per_collector": steps_per_collector, "collector_cpu_seconds": collector_cpu,
            "lag_sum": lag_sum,
            "losses": [losses["critic"], losses["actor"], _finite(losses["alpha"])],
            "resumes": resumes, "collector_restarts": restarts_before + restarts,
            "restarts": restart_log,
        })
        _write_json(state_path, {"format": _STATE_FORMAT, "version": _STATE_VERSION,
                                 "current": current, "previous": previous_state})
        extras = {"generation": str(generation).encode()}
        if best_bytes is not None:
            extras["best_policy"] = best_bytes
        learner.save_checkpoint(checkpoint_path, extras)
        previous_state = current

    outcome = None
    if len(rows) >= max_episodes:
        outcome = "episode_limit"
    elif max_env_steps is not None and env_steps >= max_env_steps:
        outcome = "step_limit"
    elif max_seconds is not None and prior_seconds >= max_seconds:
        outcome = "wall_time_limit"
    started = time.monotonic()
    if outcome is not None:  # a resumed run already at a limit: nothing to collect
        actors: list = []
        where: list[dict[str, Any]] = []
    else:
        connect(address)
        started = time.monotonic()
        seeds = [collector_seed(seed, j, resumes) for j in range(collectors)]
        actors, where = _remote_collectors(scenario, seeds, envs_per_collector, random_actions,
                                           startup_timeout)
        outcome = "episode_limit"
    per_request = steps_per_request * envs_per_collector
    steps_this_call = [0] * collectors
    in_flight: dict[Any, int] = {}
    idle: list[int] = []

    def ahead() -> bool:
        """The collectors may not run further ahead of the learner."""
        if updates_per_step is None:
            return False
        queued = env_steps + per_request * len(in_flight)
        allowed = max(batch, warmup) + learner.updates / updates_per_step
        return queued >= allowed + 2 * collectors * per_request

    def submit(j: int) -> None:
        in_flight[actors[j].collect.remote(weights_ref, version, steps_per_request)] = j

    def restart(j: int, error: Exception) -> None:
        """Collector j died: a new actor with a new seed takes its place (its requests in
        flight are dropped), or the ClusterError once the restarts are used up."""
        nonlocal restarts
        if restarts >= max_collector_restarts:
            raise ClusterError(
                f"collector {j} on scenario {scenario!r} died ({type(error).__name__}: {error}); "
                f"{restarts} collector restart{'s' if restarts != 1 else ''} made in this call, "
                f"max_collector_restarts={max_collector_restarts}") from error
        ray.kill(actors[j])
        for ref in [r for r, k in in_flight.items() if k == j]:
            del in_flight[ref]
        while j in idle:
            idle.remove(j)
        restarts += 1
        new_seed = collector_seed(seed, j, resumes, restarts_before + restarts)
        left = max(0, random_actions[j] - steps_this_call[j])
        (actors[j],), (where[j],) = _remote_collectors(scenario, [new_seed], envs_per_collector,
                                                       [left], startup_timeout)
        restart_log.append({"collector": j, "episode": len(rows), "env_steps": env_steps,
                            "collector_steps": steps_per_collector[j], "seconds": wall(),
                            "seed": new_seed,
                            "error": f"{type(error).__name__}: {error}"[:500]})
        idle.extend([j, j])

    def log_episode(ret: float, length: int, q0: float) -> bool:
        """Logs one finished episode, evaluates when due; True when the stop score is reached."""
        nonlocal best, best_bytes, threshold_episode, threshold_seconds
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
                best_bytes = learner.policy_bytes()
                learner.save_policy(out / "best.policy")
            if score >= stop_score:
                reached = True
                if not threshold_episode:
                    threshold_episode, threshold_seconds = episode, wall()
        rows.append([episode, length, ret, running, score, q0, critic, actor, losses["alpha"],
                     wall()])
        if checkpoint_every > 0 and episode % checkpoint_every == 0:
            write_checkpoint()
        elif episode % 10 == 0:
            write_log()
        if on_progress is not None:
            on_progress({"episode": episode, "reward": ret, "eval_score": score,
                         "env_steps": env_steps, "updates": learner.updates, "seconds": wall(),
                         "collector_restarts": restarts_before + restarts,
                         "collectors": [{"index": k, **w} for k, w in enumerate(where)]})
        return reached

    weights_ref = ray.put(learner.policy_bytes()) if actors else None
    finished = not actors
    try:
        for j in range(len(actors)):
            submit(j)
            submit(j)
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
                j = in_flight.pop(ref, None)
                if j is None:  # a dead collector's request, dropped by its restart
                    continue
                try:
                    t = ray.get(ref)
                except (ray.exceptions.RayActorError, ray.exceptions.ObjectLostError) as e:
                    restart(j, e)
                    continue
                except Exception as e:
                    raise _worker_error(e, f"collector {j} on scenario {scenario!r}",
                                        actors[j]) from e
                learner.add(t["observations"], t["actions"], t["rewards"],
                            t["next_observations"], t["terminated"])
                n = len(t["rewards"])
                env_steps += n
                steps_per_collector[j] += n
                steps_this_call[j] += n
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
    except DistributedError:
        # What was learnt so far is consistent here (every received batch was stored and its
        # episodes logged): keep it, so that resume=True continues from this point.
        write_checkpoint()
        raise
    finally:
        for a in actors:
            ray.kill(a)
    seconds = wall()
    policy = out / f"{stem}.policy"
    learner.save_policy(policy)
    write_checkpoint()
    result = ApexResult(
        directory=out, policy=policy, outcome=outcome, episodes=len(rows), env_steps=env_steps,
        updates=learner.updates, weight_pushes=pushes, seconds=seconds, eval_scores=eval_scores,
        threshold_episode=threshold_episode, threshold_seconds=threshold_seconds,
        collector_cpu_seconds=collector_cpu, steps_per_collector=steps_per_collector,
        mean_weight_lag=lag_sum / env_steps if env_steps else math.nan, resumes=resumes,
        collector_restarts=restarts_before + restarts, restarts_this_call=restarts)
    _write_json(out / "summary.json", {
        "scenario": settings["scenario"], "algorithm": "sac", "seed": seed, "outcome": outcome,
        "episodes": result.episodes, "steps": env_steps, "stop_score": stop_score,
        "last_eval_score": eval_scores[-1][4] if eval_scores else None,
        "best_eval_score": _finite(best),
        "threshold_episode": threshold_episode,
        "threshold_wall_time_s": _finite(threshold_seconds),
        "wall_time_s": seconds, "batch_size": batch, "updates": learner.updates,
        "collectors": collectors, "envs_per_collector": envs_per_collector,
        "steps_per_request": steps_per_request, "push_every": push_every,
        "updates_per_step": updates_per_step, "weight_pushes": pushes,
        "env_steps_per_s": _finite(result.env_steps_per_second),
        "steps_per_collector": steps_per_collector,
        "mean_weight_lag": _finite(result.mean_weight_lag),
        "resumes": resumes, "collector_restarts": result.collector_restarts,
        "collector_restarts_this_call": restarts, "restarts": restart_log,
        "load_average_at_end": " ".join(f"{x:.2f}" for x in os.getloadavg()),
        "model": os.fspath(policy),
    })
    return result
