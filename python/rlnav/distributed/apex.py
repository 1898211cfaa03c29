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
    tmp = path.with_name(f".{path.name}.{os.getpid()}.0.tmp")  # RemoveStaleTemporaries' form
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    os.replace(tmp, path)


def _finite(x: float) -> float | None:
    """A float for JSON: None for NaN and the infinities."""
    return float(x) if math.isfinite(x) else None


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


def _check_arguments(collectors: int, envs_per_collector: int, steps_per_request: int,
                     push_every: int, updates_per_step: float | None,
                     max_collector_restarts: int, force: bool, resume: bool) -> None:
    """Validating :func:`train_apex`'s arguments: raises the ValueError of the first one out of
    its range (in this order), or of ``force`` and ``resume`` together."""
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


class _ApexRun:
    """One call of :func:`train_apex`, whose steps are its methods, in order: :meth:`open` (the
    learner and the run directory), :meth:`restore` (the run so far, a resumed run's from its
    checkpoint), :meth:`start_collectors`, :meth:`learn` (the learner loop, which checkpoints
    with :meth:`write_checkpoint`) and :meth:`write_results`. Its attributes are the call's
    arguments, the learner, and the run's and this call's bookkeeping that the steps share."""

    def __init__(self, scenario: str, collectors: int, *, seed: int, envs_per_collector: int,
                 steps_per_request: int, push_every: int, updates_per_step: float | None,
                 max_env_steps: int | None, max_seconds: float | None,
                 max_collector_restarts: int, address: str | None, startup_timeout: float,
                 task_timeout: float, on_progress: Callable[[dict[str, Any]], None] | None
                 ) -> None:
        """Keeps train_apex's arguments (``scenario`` as a path string); nothing is read or
        started until :meth:`open`."""
        self.scenario = scenario
        self.collectors = collectors
        self.seed = seed
        self.envs_per_collector = envs_per_collector
        self.steps_per_request = steps_per_request
        self.push_every = push_every
        self.updates_per_step = updates_per_step
        self.max_env_steps = max_env_steps
        self.max_seconds = max_seconds
        self.max_collector_restarts = max_collector_restarts
        self.address = address
        self.startup_timeout = startup_timeout
        self.task_timeout = task_timeout
        self.on_progress = on_progress

    def open(self, out: str | os.PathLike, force: bool, resume: bool, batch_size: int | None,
             replay_capacity: int | None, update_threads: int, stop_score: float | None,
             eval_every: int | None, max_episodes: int | None) -> dict[str, Any] | None:
        """Preparing the run directory: builds the learner (the scenario's SAC agent and replay
        buffer; a scenario that does not load raises its ValueError) and, with ``resume``,
        restores it from the checkpoint in ``out`` (:func:`_load_run`), else makes ``out`` a new
        run's directory (``rlnav.RunDirectory``, the rule of ``rlnav train``). Resolves the arguments whose defaults are the
        scenario's. Returns the checkpoint's state (None for a new run), for :meth:`restore`."""
        from rlnav import _rlnav

        self.learner = _rlnav.SacLearner(self.scenario, self.seed, batch_size, replay_capacity,
                                         update_threads)
        settings = self.settings = self.learner.settings
        self.stem = f"{settings['scenario']}_sac"
        self.stop_score = settings["stop_score"] if stop_score is None else float(stop_score)
        self.eval_every = settings["eval_every"] if eval_every is None else int(eval_every)
        self.max_episodes = settings["max_episodes"] if max_episodes is None else int(max_episodes)
        self.checkpoint_every = settings["checkpoint_every"]
        self.window = settings["average_window"]
        self.batch = settings["batch_size"]
        self.warmup = settings["warmup_actions"]
        self.out = pathlib.Path(out)
        # The run directory rule of `rlnav train` (rlnav/run/run_directory.h): an earlier run is
        # refused unless replaced (force) or resumed, and the directory is locked until close().
        existing = "reuse" if resume else "replace" if force else "refuse"
        self.directory = _rlnav.RunDirectory(
            os.fspath(out), existing, [*RUN_FILES, f"{self.stem}.policy"],
            replace_hint="pass force=True to replace the run in it, or resume=True to continue it")
        try:
            if resume:
                run, self.generation, self.rows, self.best_bytes = _load_run(
                    self.out, self.learner, settings["scenario"], self.seed)
            else:
                run, self.generation, self.rows, self.best_bytes = None, 0, [], None
        except BaseException:
            self.close()
            raise
        return run

    def restore(self, run: dict[str, Any] | None) -> None:
        """Resume: the run so far, a new run's zeros or, from ``run`` (the state of a resumed
        run's checkpoint), its counts, evaluations, best score and wall time, with train_log.csv
        and best.policy put back to the checkpoint's; then this call's bookkeeping (the warm-up's
        random actions left, split over the collectors)."""
        from rlnav import _rlnav

        out, collectors = self.out, self.collectors
        # The run so far (a resumed run's from its state file), and this call's bookkeeping.
        self.eval_scores: list[tuple[int, int, int, float, float]] = []
        self.env_steps = 0
        self.steps_per_collector = [0] * collectors
        self.collector_cpu = 0.0
        self.lag_sum = 0.0
        self.since_push = 0
        self.pushes = 0
        self.losses: dict[str, Any] = {"critic": [0.0, 0], "actor": [0.0, 0], "alpha": math.nan}
        self.best = -math.inf
        self.threshold_episode, self.threshold_seconds = 0, math.nan
        self.prior_seconds = 0.0
        self.resumes = 0
        self.restarts_before = 0  # over the run's earlier calls
        self.restart_log: list[dict[str, Any]] = []
        if run is not None:
            self.eval_scores = [(*e[:4], math.nan if e[4] is None else e[4])
                                for e in run["eval_scores"]]
            self.env_steps = run["env_steps"]
            self.steps_per_collector = run["steps_per_collector"] + [0] * max(
                0, collectors - len(run["steps_per_collector"]))
            self.collector_cpu = run["collector_cpu_seconds"]
            self.lag_sum = run["lag_sum"]
            self.since_push = run["since_push"]
            self.pushes = run["weight_pushes"]
            critic, actor, alpha = run["losses"]
            self.losses = {"critic": list(critic), "actor": list(actor),
                           "alpha": math.nan if alpha is None else alpha}
            self.best = -math.inf if run["best"] is None else run["best"]
            self.threshold_episode = run["threshold_episode"]
            self.threshold_seconds = (math.nan if run["threshold_seconds"] is None
                                      else run["threshold_seconds"])
            self.prior_seconds = run["seconds"]
            self.resumes = run["resumes"] + 1
            self.restarts_before = run["collector_restarts"]
            self.restart_log = list(run["restarts"])  # run stays the checkpoint's (previous_state)
            # What followed the checkpoint is gone: the log and best.policy are the checkpoint's.
            if self.rows:
                _rlnav.write_training_log(self.rows, out / "train_log.csv")
            elif (out / "train_log.csv").exists():
                (out / "train_log.csv").unlink()
            if self.best_bytes is None:
                (out / "best.policy").unlink(missing_ok=True)
            elif not (out / "best.policy").is_file() or (
                    (out / "best.policy").read_bytes() != self.best_bytes):
                tmp = out / f".best.policy.{os.getpid()}.0.tmp"
                tmp.write_bytes(self.best_bytes)
                os.replace(tmp, out / "best.policy")
        random_left = max(0, self.warmup - self.env_steps)  # none after a resume past the warm-up
        self.random_actions = [
            random_left // collectors + (1 if j < random_left % collectors else 0)
            for j in range(collectors)]
        self.version = self.pushes
        self.restarts = 0  # this call's
        self.previous_state = run
        self.checkpoint_path, self.state_path = out / "checkpoint.rlckpt", out / STATE_FILE

    def wall(self) -> float:
        """The run's wall seconds: its earlier calls' and this call's since the collectors'
        start."""
        return self.prior_seconds + time.monotonic() - self.started

    def write_log(self) -> None:
        """Writes train_log.csv (once the run has a row)."""
        from rlnav import _rlnav

        if self.rows:
            _rlnav.write_training_log(self.rows, self.out / "train_log.csv")

    def write_checkpoint(self) -> None:
        """The log, then the state (keeping the previous generation's), then the checkpoint: a
        crash between any two leaves a checkpoint whose state is in the state file."""
        self.generation += 1
        self.write_log()
        rows, losses = self.rows, self.losses
        current = copy.deepcopy({  # not the lists that go on changing
            "generation": self.generation, "scenario": self.settings["scenario"],
            "seed": self.seed, "episodes": len(rows),
            "last_row": [_finite(x) for x in rows[-1]] if rows else None,
            "env_steps": self.env_steps, "updates": self.learner.updates,
            "weight_pushes": self.pushes, "since_push": self.since_push, "seconds": self.wall(),
            "eval_scores": [[*e[:4], _finite(e[4])] for e in self.eval_scores],
            "best": _finite(self.best), "threshold_episode": self.threshold_episode,
            "threshold_seconds": _finite(self.threshold_seconds),
            "steps_per_collector": self.steps_per_collector,
            "collector_cpu_seconds": self.collector_cpu, "lag_sum": self.lag_sum,
            "losses": [losses["critic"], losses["actor"], _finite(losses["alpha"])],
            "resumes": self.resumes, "collector_restarts": self.restarts_before + self.restarts,
            "restarts": self.restart_log,
        })
        _write_json(self.state_path, {"format": _STATE_FORMAT, "version": _STATE_VERSION,
                                      "current": current, "previous": self.previous_state})
        extras = {"generation": str(self.generation).encode()}
        if self.best_bytes is not None:
            extras["best_policy"] = self.best_bytes
        self.learner.save_checkpoint(self.checkpoint_path, extras)
        self.previous_state = current

    def start_collectors(self) -> None:
        """Starting the cluster actors: connects to the cluster and starts the collectors
        (:func:`_remote_collectors`, with this call's seeds and random actions), unless a resumed
        run is already at a limit. Sets the outcome so far and the start of this call's wall
        time."""
        self.outcome = None
        if len(self.rows) >= self.max_episodes:
            self.outcome = "episode_limit"
        elif self.max_env_steps is not None and self.env_steps >= self.max_env_steps:
            self.outcome = "step_limit"
        elif self.max_seconds is not None and self.prior_seconds >= self.max_seconds:
            self.outcome = "wall_time_limit"
        self.started = time.monotonic()
        if self.outcome is not None:  # a resumed run already at a limit: nothing to collect
            self.actors: list = []
            self.where: list[dict[str, Any]] = []
        else:
            connect(self.address)
            self.started = time.monotonic()
            seeds = [collector_seed(self.seed, j, self.resumes) for j in range(self.collectors)]
            self.actors, self.where = _remote_collectors(
                self.scenario, seeds, self.envs_per_collector, self.random_actions,
                self.startup_timeout)
            self.outcome = "episode_limit"

    def ahead(self) -> bool:
        """The collectors may not run further ahead of the learner."""
        if self.updates_per_step is None:
            return False
        queued = self.env_steps + self.per_request * len(self.in_flight)
        allowed = max(self.batch, self.warmup) + self.learner.updates / self.updates_per_step
        return queued >= allowed + 2 * self.collectors * self.per_request

    def submit(self, j: int) -> None:
        """Sends collector j a request, with the newest weights."""
        self.in_flight[self.actors[j].collect.remote(self.weights_ref, self.version,
                                                     self.steps_per_request)] = j

    def restart(self, j: int, error: Exception) -> None:
        """Collector j died: a new actor with a new seed takes its place (its requests in
        flight are dropped), or the ClusterError once the restarts are used up."""
        import ray

        if self.restarts >= self.max_collector_restarts:
            raise ClusterError(
                f"collector {j} on scenario {self.scenario!r} died "
                f"({type(error).__name__}: {error}); "
                f"{self.restarts} collector restart{'s' if self.restarts != 1 else ''} made in "
                f"this call, max_collector_restarts={self.max_collector_restarts}") from error
        ray.kill(self.actors[j])
        for ref in [r for r, k in self.in_flight.items() if k == j]:
            del self.in_flight[ref]
        while j in self.idle:
            self.idle.remove(j)
        self.restarts += 1
        new_seed = collector_seed(self.seed, j, self.resumes, self.restarts_before + self.restarts)
        left = max(0, self.random_actions[j] - self.steps_this_call[j])
        (self.actors[j],), (self.where[j],) = _remote_collectors(
            self.scenario, [new_seed], self.envs_per_collector, [left], self.startup_timeout)
        self.restart_log.append({"collector": j, "episode": len(self.rows),
                                 "env_steps": self.env_steps,
                                 "collector_steps": self.steps_per_collector[j],
                                 "seconds": self.wall(), "seed": new_seed,
                                 "error": f"{type(error).__name__}: {error}"[:500]})
        self.idle.extend([j, j])

    def log_episode(self, ret: float, length: int, q0: float) -> bool:
        """Logs one finished episode, evaluates when due; True when the stop score is reached."""
        learner, rows, losses = self.learner, self.rows, self.losses
        episode = len(rows) + 1
        window = self.window
        recent = [r[2] for r in rows[-(window - 1):]] if window > 1 else []
        running = (ret + sum(recent)) / (1 + len(recent))
        critic = losses["critic"][0] / losses["critic"][1] if losses["critic"][1] else math.nan
        actor = losses["actor"][0] / losses["actor"][1] if losses["actor"][1] else math.nan
        losses["critic"], losses["actor"] = [0.0, 0], [0.0, 0]
        score = math.nan
        reached = False
        if self.eval_every > 0 and episode % self.eval_every == 0:
            score = learner.evaluate()
            self.eval_scores.append((episode, self.env_steps, learner.updates, self.wall(), score))
            if score > self.best:
                self.best = score
                self.best_bytes = learner.policy_bytes()
                learner.save_policy(self.out / "best.policy")
            if score >= self.stop_score:
                reached = True
                if not self.threshold_episode:
                    self.threshold_episode, self.threshold_seconds = episode, self.wall()
        rows.append([episode, length, ret, running, score, q0, critic, actor, losses["alpha"],
                     self.wall()])
        if self.checkpoint_every > 0 and episode % self.checkpoint_every == 0:
            self.write_checkpoint()
        elif episode % 10 == 0:
            self.write_log()
        if self.on_progress is not None:
            self.on_progress({"episode": episode, "reward": ret, "eval_score": score,
                              "env_steps": self.env_steps, "updates": learner.updates,
                              "seconds": self.wall(),
                              "collector_restarts": self.restarts_before + self.restarts,
                              "collectors": [{"index": k, **w} for k, w in enumerate(self.where)]})
        return reached

    def learn(self) -> None:
        """The main learner loop: stores the collectors' transitions as they arrive, logs their
        finished episodes (:meth:`log_episode`), runs updates up to the next weight push and
        keeps every collector's two requests in flight (held back by :meth:`ahead`), until the
        stop score or a limit sets the outcome. A collector that dies is replaced
        (:meth:`restart`); on a ClusterError or WorkerError the run is checkpointed before it
        is raised. The collectors are killed at the end, whatever happens."""
        import numpy as np
        import ray

        self.per_request = self.steps_per_request * self.envs_per_collector
        self.steps_this_call = [0] * self.collectors
        self.in_flight: dict[Any, int] = {}
        self.idle: list[int] = []
        learner, in_flight, idle = self.learner, self.in_flight, self.idle
        finished = not self.actors
        try:
            # Inside the try: should the first put fail, the collectors are still killed.
            self.weights_ref = ray.put(learner.policy_bytes()) if self.actors else None
            for j in range(len(self.actors)):
                self.submit(j)
                self.submit(j)
            while not finished:
                # 1. Store what has arrived; block only when there is no update to run.
                can_update = learner.replay_size >= self.batch and (
                    self.updates_per_step is None
                    or learner.updates < self.updates_per_step * self.env_steps)
                if can_update:
                    done = (ray.wait(list(in_flight), num_returns=len(in_flight), timeout=0)[0]
                            if in_flight else [])
                else:
                    if not in_flight:  # nothing to wait for (not reached: ahead() is then False)
                        self.submit(idle.pop(0))
                    done, _ = ray.wait(list(in_flight), num_returns=1, timeout=self.task_timeout)
                    if not done:
                        raise ClusterError(
                            f"no transitions from any of the {self.collectors} collectors within "
                            f"{self.task_timeout:g} s")
                for ref in done:
                    j = in_flight.pop(ref, None)
                    if j is None:  # a dead collector's request, dropped by its restart
                        continue
                    try:
                        t = ray.get(ref)
                    except (ray.exceptions.RayActorError, ray.exceptions.ObjectLostError) as e:
                        self.restart(j, e)
                        continue
                    except Exception as e:
                        raise _worker_error(e, f"collector {j} on scenario {self.scenario!r}",
                                            self.actors[j]) from e
                    learner.add(t["observations"], t["actions"], t["rewards"],
                                t["next_observations"], t["terminated"])
                    n = len(t["rewards"])
                    self.env_steps += n
                    self.steps_per_collector[j] += n
                    self.steps_this_call[j] += n
                    self.collector_cpu += t["cpu_seconds"]
                    self.lag_sum += n * (self.version - max(t["version"], 0))
                    q0 = (learner.q_values(t["episode_first_observations"],
                                           t["episode_first_actions"])
                          if len(t["episode_returns"]) else np.zeros(0))
                    for ret, length, q in zip(t["episode_returns"], t["episode_lengths"], q0):
                        if self.log_episode(float(ret), int(length), float(q)):
                            self.outcome, finished = "threshold_reached", True
                            break
                        if len(self.rows) >= self.max_episodes:
                            self.outcome, finished = "episode_limit", True
                            break
                    if finished:
                        break
                    idle.append(j)
                if (not finished and self.max_env_steps is not None
                        and self.env_steps >= self.max_env_steps):
                    self.outcome, finished = "step_limit", True
                if (not finished and self.max_seconds is not None
                        and self.wall() >= self.max_seconds):
                    self.outcome, finished = "wall_time_limit", True
                if finished:
                    break
                while idle and not self.ahead():
                    self.submit(idle.pop(0))
                # 2. Updates, up to the next weight push.
                allowed = self.push_every - self.since_push
                if self.updates_per_step is not None:
                    allowed = min(allowed,
                                  math.floor(self.updates_per_step * self.env_steps)
                                  - learner.updates)
                if learner.replay_size >= self.batch and allowed > 0:
                    stats = learner.update(allowed)
                    self.since_push += stats["updates"]
                    losses = self.losses
                    if stats["updates"]:
                        losses["critic"][0] += stats["critic_loss"] * stats["updates"]
                        losses["critic"][1] += stats["updates"]
                        if not math.isnan(stats["actor_loss"]):
                            losses["actor"][0] += stats["actor_loss"] * stats["updates"]
                            losses["actor"][1] += stats["updates"]
                        losses["alpha"] = stats["alpha"]
                    if self.since_push >= self.push_every:
                        self.version += 1
                        self.pushes += 1
                        self.since_push = 0
                        self.weights_ref = ray.put(learner.policy_bytes())
                    while idle and not self.ahead():
                        self.submit(idle.pop(0))
        except DistributedError:
            # What was learnt so far is consistent here (every received batch was stored and its
            # episodes logged): keep it, so that resume=True continues from this point.
            self.write_checkpoint()
            raise
        finally:
            for a in self.actors:
                ray.kill(a)

    def close(self) -> None:
        """Releases the run directory (removed again if the run wrote nothing into it)."""
        directory = getattr(self, "directory", None)
        if directory is not None:
            directory.close()

    def write_results(self) -> ApexResult:
        """Writing the results: the final policy (``<scenario>_sac.policy``), the last checkpoint
        and summary.json. Returns the run's :class:`ApexResult`."""
        seconds = self.wall()
        out, learner, env_steps = self.out, self.learner, self.env_steps
        restarts, eval_scores = self.restarts, self.eval_scores
        policy = out / f"{self.stem}.policy"
        learner.save_policy(policy)
        self.write_checkpoint()
        result = ApexResult(
            directory=out, policy=policy, outcome=self.outcome, episodes=len(self.rows),
            env_steps=env_steps, updates=learner.updates, weight_pushes=self.pushes,
            seconds=seconds, eval_scores=eval_scores, threshold_episode=self.threshold_episode,
            threshold_seconds=self.threshold_seconds, collector_cpu_seconds=self.collector_cpu,
            steps_per_collector=self.steps_per_collector,
            mean_weight_lag=self.lag_sum / env_steps if env_steps else math.nan,
            resumes=self.resumes, collector_restarts=self.restarts_before + restarts,
            restarts_this_call=restarts)
        _write_json(out / "summary.json", {
            "scenario": self.settings["scenario"], "algorithm": "sac", "seed": self.seed,
            "outcome": self.outcome, "episodes": result.episodes, "steps": env_steps,
            "stop_score": self.stop_score,
            "last_eval_score": eval_scores[-1][4] if eval_scores else None,
            "best_eval_score": _finite(self.best),
            "threshold_episode": self.threshold_episode,
            "threshold_wall_time_s": _finite(self.threshold_seconds),
            "wall_time_s": seconds, "batch_size": self.batch, "updates": learner.updates,
            "collectors": self.collectors, "envs_per_collector": self.envs_per_collector,
            "steps_per_request": self.steps_per_request, "push_every": self.push_every,
            "updates_per_step": self.updates_per_step, "weight_pushes": self.pushes,
            "env_steps_per_s": _finite(result.env_steps_per_second),
            "steps_per_collector": self.steps_per_collector,
            "mean_weight_lag": _finite(result.mean_weight_lag),
            "resumes": self.resumes, "collector_restarts": result.collector_restarts,
            "collector_restarts_this_call": restarts, "restarts": self.restart_log,
            "load_average_at_end": " ".join(f"{x:.2f}" for x in os.getloadavg()),
            "model": os.fspath(policy),
        })
        return result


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
      ``<scenario>_sac.policy`` and ``summary.json``. An ``out`` that holds any file is refused
      (``FileExistsError``) unless ``force`` (the earlier run's files are replaced) or
      ``resume``, and it is locked while the run writes (``rlnav.RunDirectory``).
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
    # Ray first, as the loop needs it: without it this is the ImportError, before any argument
    # is checked.
    import ray  # noqa: F401

    _check_arguments(collectors, envs_per_collector, steps_per_request, push_every,
                     updates_per_step, max_collector_restarts, force, resume)
    run = _ApexRun(os.fspath(scenario), collectors, seed=seed,
                   envs_per_collector=envs_per_collector, steps_per_request=steps_per_request,
                   push_every=push_every, updates_per_step=updates_per_step,
                   max_env_steps=max_env_steps, max_seconds=max_seconds,
                   max_collector_restarts=max_collector_restarts, address=address,
                   startup_timeout=startup_timeout, task_timeout=task_timeout,
                   on_progress=on_progress)
    try:
        state = run.open(out, force, resume, batch_size, replay_capacity, update_threads,
                         stop_score, eval_every, max_episodes)
        run.restore(state)
        run.start_collectors()
        run.learn()
        return run.write_results()
    finally:
        run.close()
