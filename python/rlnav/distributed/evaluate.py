"""Large evaluations on Ray: the episodes of ``rlnav eval`` fanned out to actors.

Each actor builds its own env and loads its own policy (nothing native is pickled: the policy
travels as the bytes of its file), runs the episodes it is sent, and returns each episode's record
as the bytes of its record files (docs/records.md). The driver writes those files in episode order
and computes metrics.json from them with the library's own code, so the result does not depend on
which actor ran which episode: it is byte for byte the metrics.json and the records of a local
``rlnav eval`` with the same seeds.
"""

from __future__ import annotations

import dataclasses
import math
import os
import pathlib
import shutil
import tempfile
import time
from typing import Any, Callable, Sequence

from rlnav.distributed._cluster import (
    ClusterError,
    WorkerError,
    cluster_cpus,
    connect,
    worker_description,
)

#: The files of one record directory (EpisodeRecord.write), in the order they are sent.
RECORD_FILES = ("episode.csv", "robots.csv", "obstacles.csv")


class _EvaluationWorker:
    """One Ray actor: an env of the scenario and the policy, built inside the actor. They are
    built in the constructor, so that an actor Ray restarts on another node (its node died) has
    them again; a failure is kept and raised by every call, with the worker's own message."""

    def __init__(self, scenario: str, policy_name: str, policy_bytes: bytes) -> None:
        self._error: Exception | None = None
        try:
            self._load(scenario, policy_name, policy_bytes)
        except Exception as e:  # raised again by setup() and run(), on the driver's request
            self._error = e

    def _load(self, scenario: str, policy_name: str, policy_bytes: bytes) -> None:
        import ray

        import rlnav

        self._node = ray.get_runtime_context().get_node_id()
        # Nothing is left on the worker's disk: Ray kills actors without running destructors.
        with tempfile.TemporaryDirectory(prefix="rlnav-eval-worker-") as scratch:
            policy_path = os.path.join(scratch, os.path.basename(policy_name))
            with open(policy_path, "wb") as f:
                f.write(policy_bytes)
            self._policy = rlnav.load_policy(policy_path)
        self._env = rlnav.RlnavEnv(scenario, record=True)
        obs_dim = self._env.observation_space.shape[0]
        if self._policy.observation_dim != obs_dim:
            raise ValueError(
                f"policy {policy_name!r} takes {self._policy.observation_dim} observations, "
                f"scenario {scenario!r} gives {obs_dim}"
            )

    def where(self) -> str:
        """Which process on which machine this actor is, for error messages."""
        return worker_description()

    def setup(self) -> dict[str, Any]:
        """Where the actor runs; raises what building its env or policy raised."""
        if self._error is not None:
            raise self._error
        return {"node": self._node, "pid": os.getpid()}

    def plan(self, episodes: int | None, seeds: list[int] | None) -> list[tuple[int, list | None]]:
        """(seed, start) of every episode, as ``rlnav eval`` chooses them: the scenario's starts
        (and its seeds) without ``episodes`` and ``seeds``, else random starts with the
        scenario's seeds (``--episodes N``) or the given ones."""
        core = self._env.core
        if seeds is not None:
            return [(int(s), None) for s in seeds]
        if episodes is None:
            starts = core.evaluation_starts
            count = len(starts) if starts else len(core.evaluation_seeds)
            return [
                (core.evaluation_seed(i), list(starts[i]) if starts else None)
                for i in range(count)
            ]
        return [(core.evaluation_seed(i), None) for i in range(episodes)]

    def run(self, jobs: list[tuple[int, int, list | None]]
            ) -> tuple[list[tuple[int, str, list[bytes]]], float]:
        """Runs episodes (index, seed, start) and returns (index, node, record file bytes) of
        each and the CPU seconds this process spent on them."""
        if self._error is not None:
            raise self._error
        cpu = time.process_time()
        results = []
        with tempfile.TemporaryDirectory(prefix="rlnav-eval-worker-") as scratch:
            for index, seed, start in jobs:
                results.append(self._episode(index, seed, start, os.path.join(scratch, "record")))
        return results, time.process_time() - cpu

    def _episode(self, index: int, seed: int, start: list | None,
                 directory: str) -> tuple[int, str, list[bytes]]:
        options = {"start": start} if start is not None else None
        obs, _ = self._env.reset(seed=seed, options=options)
        while True:
            obs, _, terminated, truncated, _ = self._env.step(self._policy.act(obs))
            if terminated or truncated:
                break
        self._env.episode_record().write(directory)
        files = []
        for name in RECORD_FILES:
            with open(os.path.join(directory, name), "rb") as f:
                files.append(f.read())
        shutil.rmtree(directory)
        return index, self._node, files


@dataclasses.dataclass
class Evaluation:
    """What :func:`evaluate` gathered."""

    #: The metrics.json keys (success_rate, reward_mean, ...) as ``rlnav.evaluate`` returns them.
    metrics: dict[str, Any]
    #: The text of metrics.json, byte for byte ``rlnav eval``'s for the same episodes.
    metrics_json: str
    #: One EpisodeRecord per episode, in episode order.
    records: list
    #: (seed, start or None) of every episode.
    episodes: list[tuple[int, list | None]]
    #: Episodes run per Ray node id.
    episodes_per_node: dict[str, int]
    #: Wall seconds from the first actor's creation to the last record written.
    seconds: float
    #: CPU seconds the actors spent running episodes (summed over actors).
    worker_cpu_seconds: float
    #: Wall seconds the driver spent after the last episode: writing and reading the records,
    #: computing the metrics.
    gather_seconds: float


def _policy_file(policy: Any) -> tuple[str, bytes]:
    """The name and bytes of a policy given as a file, a shipped model's name, or a loaded
    rlnav.Policy."""
    import rlnav

    if isinstance(policy, rlnav.Policy):
        path = pathlib.Path(policy.path)
    elif isinstance(policy, (str, os.PathLike)):
        path = pathlib.Path(policy)
        if not path.is_file() and path.parent == pathlib.Path("."):
            path = pathlib.Path(rlnav.model_directory()) / path
        if not path.is_file():
            raise FileNotFoundError(f"policy: no such file or shipped model: {os.fspath(policy)!r}")
    else:
        raise TypeError(
            "policy: expected a .policy file, a shipped model's name or an rlnav.Policy, got "
            f"{type(policy).__name__} (a Python policy object would have to be pickled to the "
            "workers; save it as a .policy file)"
        )
    return path.name, path.read_bytes()


def _worker_error(e: BaseException, what: str, actor: Any = None) -> WorkerError:
    """The driver's error for an exception raised in an actor, with where the actor runs."""
    import ray

    cause, where = e, ""
    if isinstance(e, ray.exceptions.RayTaskError):
        cause = e.cause if getattr(e, "cause", None) is not None else e
        if actor is not None:
            try:
                where = f" [{ray.get(actor.where.remote(), timeout=10)}]"
            except Exception:  # the actor is gone: the message is still the worker's
                pass
    message = f"{type(cause).__name__}: {cause}".strip()
    return WorkerError(f"{what}: {message}{where}")


def _write_atomically(path: pathlib.Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def evaluate(
    scenario: str | os.PathLike,
    policy: Any,
    episodes: int | None = None,
    seeds: int | Sequence[int] | None = None,
    *,
    out: str | os.PathLike | None = None,
    force: bool = False,
    address: str | None = None,
    workers: int | None = None,
    episodes_per_task: int | None = None,
    startup_timeout: float = 120.0,
    task_timeout: float = 600.0,
    on_progress: Callable[[int, int], None] | None = None,
) -> Evaluation:
    """Runs ``rlnav eval``'s episodes of ``policy`` on ``scenario`` on Ray actors and gathers
    their records and metrics.

    - ``episodes`` and ``seeds`` None: the scenario's evaluation protocol (its starts and seeds;
      ``rlnav eval SCENARIO``). ``episodes=N``: N episodes from random starts reset with the
      scenario's seeds (``rlnav eval SCENARIO --episodes N``). ``seeds``: an int is the first seed
      (episode i gets seeds + i), a sequence one seed per episode, from random starts; with
      ``episodes`` too, an int seed gives that many episodes and a sequence must have that
      length. The same episodes are what ``rlnav eval`` runs for a scenario whose ``evaluation``
      has these seeds, with ``--episodes`` (tests/python/test_distributed_evaluate.py).
    - ``scenario`` is resolved on the workers: a built-in name, or a YAML file that every node
      can read. ``policy`` is a ``.policy`` file, a shipped model's name or an
      :class:`rlnav.Policy`; its bytes are sent to the actors.
    - ``out``: writes ``records/epNNN/`` and ``metrics.json`` there as ``rlnav eval`` does (an
      existing ``metrics.json`` or ``records`` is refused unless ``force``).
    - ``workers``: actors of one CPU each (default: the cluster's CPUs, at most one per
      episode), spread over the nodes; ``episodes_per_task`` how many episodes an actor runs per
      request (default: a quarter of an even share, so faster nodes take more).
    - An actor that cannot start within ``startup_timeout`` s (too few free CPUs), or no episode
      finishing for ``task_timeout`` s, is a :class:`ClusterError`; a scenario or policy that does
      not load on a worker, or an episode that raises, a :class:`WorkerError` naming the node. An
      actor whose node dies is restarted elsewhere and its episodes rerun (same seeds, same
      records); an actor that cannot be restarted leaves its episodes to the others.
      ``on_progress(done, total)`` is called on the driver as episodes arrive.
    """
    import ray

    import rlnav
    from rlnav import _rlnav

    if isinstance(seeds, bool) or (seeds is not None and not isinstance(seeds, int)
                                   and not isinstance(seeds, Sequence)):
        raise TypeError(f"seeds: expected an int or a sequence of ints, got {type(seeds).__name__}")
    if isinstance(seeds, int):
        if episodes is None:
            raise ValueError("seeds: a first seed needs episodes=N")
        seeds = [seeds + i for i in range(episodes)]
    if seeds is not None:
        seeds = [int(s) for s in seeds]
        if episodes is not None and episodes != len(seeds):
            raise ValueError(f"episodes: {episodes} given with {len(seeds)} seeds")
        if not seeds:
            raise ValueError("seeds: expected at least one seed")
        for s in seeds:
            if not 0 <= s < 2**64:
                raise ValueError(f"seeds: expected values in [0, 2^64), got {s}")
    if episodes is not None and not 1 <= episodes <= 10000:
        raise ValueError(f"episodes: expected 1 to 10000 (as rlnav eval), got {episodes}")
    if out is not None:
        out = pathlib.Path(out)
        if not force and ((out / "metrics.json").exists() or (out / "records").exists()):
            raise FileExistsError(
                f"out: {os.fspath(out)!r} holds an earlier evaluation (pass force=True)"
            )
    policy_name, policy_bytes = _policy_file(policy)
    scenario = os.fspath(scenario)
    connect(address)
    cpus = cluster_cpus()
    if workers is None:
        workers = max(1, cpus)
    if workers < 1:
        raise ValueError(f"workers: expected >= 1, got {workers}")
    upper = len(seeds) if seeds is not None else (episodes if episodes is not None else workers)
    workers = min(workers, upper)

    started = time.monotonic()
    actor_class = ray.remote(_EvaluationWorker).options(
        num_cpus=1, max_restarts=3, max_task_retries=-1, scheduling_strategy="SPREAD"
    )
    policy_ref = ray.put(policy_bytes)
    actors = [actor_class.remote(scenario, policy_name, policy_ref) for _ in range(workers)]
    try:
        setups = [a.setup.remote() for a in actors]
        ready, pending = ray.wait(setups, num_returns=len(setups), timeout=startup_timeout)
        if pending:
            # A worker that failed is the clearer message; else the cluster is too small.
            for ref in ready:
                try:
                    ray.get(ref)
                except Exception as e:
                    raise _worker_error(e, f"scenario {scenario!r} / policy {policy_name!r} "
                                           f"failed to load on a worker",
                                        actors[setups.index(ref)]) from e
            raise ClusterError(
                f"{len(pending)} of {workers} evaluation actors (1 CPU each) did not start "
                f"within {startup_timeout:g} s; the cluster has {cpus} CPUs "
                f"({ray.available_resources().get('CPU', 0):g} free): pass workers= or free CPUs"
            )
        for ref in ready:
            try:
                ray.get(ref)
            except Exception as e:
                raise _worker_error(e, f"scenario {scenario!r} / policy {policy_name!r} failed "
                                       f"to load on a worker", actors[setups.index(ref)]) from e
        try:
            plan = ray.get(actors[0].plan.remote(episodes, seeds), timeout=task_timeout)
        except Exception as e:
            raise _worker_error(e, f"scenario {scenario!r}: no evaluation plan") from e
        count = len(plan)
        if episodes_per_task is None:
            episodes_per_task = max(1, min(50, math.ceil(count / (4 * workers))))
        jobs = [(i, plan[i][0], plan[i][1]) for i in range(count)]
        chunks = [jobs[k:k + episodes_per_task] for k in range(0, count, episodes_per_task)]

        files: dict[int, list[bytes]] = {}
        per_node: dict[str, int] = {}
        in_flight: dict[Any, tuple[Any, list]] = {}
        queue = list(reversed(chunks))  # popped from the end: in episode order
        live = set(range(len(actors)))
        worker_cpu = 0.0

        def submit(actor: Any) -> None:
            if queue:
                chunk = queue.pop()
                in_flight[actor.run.remote(chunk)] = (actor, chunk)

        for actor in actors:  # two requests per actor hide the round trip
            submit(actor)
            submit(actor)
        while in_flight:
            done, _ = ray.wait(list(in_flight), num_returns=1, timeout=task_timeout)
            if not done:
                waiting = sorted(j[0] for _, chunk in in_flight.values() for j in chunk)
                raise ClusterError(
                    f"no evaluation episode finished within {task_timeout:g} s (episodes "
                    f"{waiting[:10]}{' ...' if len(waiting) > 10 else ''} pending)"
                )
            ref = done[0]
            actor, chunk = in_flight.pop(ref)
            try:
                results, cpu_seconds = ray.get(ref)
                worker_cpu += cpu_seconds
            except ray.exceptions.RayActorError as e:
                # The actor is gone for good (Ray retries a request while it restarts the actor
                # elsewhere, up to max_restarts): its episodes go to the other actors.
                queue.append(chunk)
                live.discard(next(i for i, a in enumerate(actors) if a is actor))
                if not live:
                    raise ClusterError(f"every evaluation actor died ({e})") from e
                for other in [a for i, a in enumerate(actors) if i in live]:
                    if not any(a is other for a, _ in in_flight.values()):
                        submit(other)
                continue
            except Exception as e:
                raise _worker_error(
                    e, f"episodes {chunk[0][0]}-{chunk[-1][0]} (seed {chunk[0][1]}, ...) of "
                       f"scenario {scenario!r} failed on a worker", actor) from e
            for index, node, record_files in results:
                files[index] = record_files
                per_node[node] = per_node.get(node, 0) + 1
            submit(actor)
            if on_progress is not None:
                on_progress(len(files), count)
    finally:
        for a in actors:
            ray.kill(a)

    gather_started = time.monotonic()
    scratch = None
    if out is None:
        scratch = tempfile.mkdtemp(prefix="rlnav-eval-")
        records_dir = pathlib.Path(scratch) / "records"
    else:
        records_dir = out / "records"
        if records_dir.exists():
            shutil.rmtree(records_dir)
    try:
        records = []
        for i in range(count):
            directory = records_dir / f"ep{i:03d}"
            directory.mkdir(parents=True)
            for name, data in zip(RECORD_FILES, files[i]):
                (directory / name).write_bytes(data)
            records.append(_rlnav.read_record(os.fspath(directory)))
        metrics_json = _rlnav.metrics_json(records)
        if out is not None:
            _write_atomically(out / "metrics.json", metrics_json)
    finally:
        if scratch is not None:
            shutil.rmtree(scratch, ignore_errors=True)
    return Evaluation(
        metrics=rlnav.metrics(records),
        metrics_json=metrics_json,
        records=records,
        episodes=[(seed, start) for seed, start in plan],
        episodes_per_node=per_node,
        seconds=time.monotonic() - started,
        worker_cpu_seconds=worker_cpu,
        gather_seconds=time.monotonic() - gather_started,
    )
