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
#: What an evaluation writes in ``out`` (given to the run directory; ``force=True`` replaces them
#: at the end, when the records are written): ``episodes/epNNN/`` and metrics.json, the layout of
#: ``rlnav run`` and ``rlnav eval``. ``records/`` is where ``rlnav eval`` and this function wrote
#: the records before issue 28; ``force=True`` removes it with the rest.
OUTPUTS = ("episodes", "metrics.json")
LEGACY_OUTPUTS = ("records",)


class _EvaluationWorker:
    """One Ray actor: the library's run layer (``rlnav.ScenarioRunner``: the scenario's env, the
    policy inside the scenario's deployment layers, as ``rlnav eval`` runs them), built inside the
    actor. It is built in the constructor, so that an actor Ray restarts on another node (its node
    died) has it again; a failure is kept and raised by every call, with the worker's own
    message."""

    def __init__(self, scenario: str, policy: tuple[str, bytes | None],
                 shield: bool | None) -> None:
        self._error: Exception | None = None
        try:
            self._load(scenario, policy, shield)
        except Exception as e:  # raised again by setup() and run(), on the driver's request
            self._error = e

    def _load(self, scenario: str, policy: tuple[str, bytes | None],
              shield: bool | None) -> None:
        import ray

        from rlnav import _rlnav

        self._node = ray.get_runtime_context().get_node_id()
        self._runner = _rlnav.ScenarioRunner(scenario, [policy], shield)

    def where(self) -> str:
        """Which process on which machine this actor is, for error messages."""
        return worker_description()

    def setup(self) -> dict[str, Any]:
        """Where the actor runs; raises what building its env or policy raised."""
        if self._error is not None:
            raise self._error
        return {"node": self._node, "pid": os.getpid()}

    def run(self, jobs: list[tuple[int, int, list | None]]
            ) -> tuple[list[tuple[int, str, list[bytes]]], float]:
        """Runs episodes (index, seed, start) and returns (index, node, record file bytes) of
        each and the CPU seconds this process spent on them."""
        if self._error is not None:
            raise self._error
        cpu = time.process_time()
        # The record's files are made in memory: an actor killed mid-run (Ctrl-C on the driver,
        # a lost node) leaves nothing on its machine's disk.
        results = [(index, self._node, list(self._runner.run(seed, start).files()))
                   for index, seed, start in jobs]
        return results, time.process_time() - cpu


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


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`evaluate`: the episodes that completed are written (with ``out``)
    as ``rlnav eval`` writes them after an interrupt, and are :attr:`evaluation`."""

    def __init__(self, message: str, evaluation: "Evaluation") -> None:
        super().__init__(message)
        #: What completed: the records and metrics of the episodes done, in episode order.
        self.evaluation = evaluation


def _policy_source(policy: Any) -> tuple[str, bytes | None]:
    """The policy made portable by the library (a controller's name, or a policy file's name and
    bytes), from a name, a file or a loaded rlnav.Policy."""
    import rlnav
    from rlnav import _rlnav

    if isinstance(policy, rlnav.Policy):
        return _rlnav.policy_source(os.fspath(policy.path))
    if isinstance(policy, (str, os.PathLike)):
        if os.fspath(policy) == "default":  # the best shipped policy, chosen on the worker
            return ("default", None)
        return _rlnav.policy_source(os.fspath(policy))
    raise TypeError(
        "policy: expected a .policy file, a shipped model's name, a controller's name or an "
        f"rlnav.Policy, got {type(policy).__name__} (a Python policy object would have to be "
        "pickled to the workers; save it as a .policy file)"
    )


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
    tmp = path.with_name(f".{path.name}.{os.getpid()}.0.tmp")  # RemoveStaleTemporaries' form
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
    shield: bool | None = None,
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
    - ``scenario`` is resolved on the driver (for the plan) and on the workers: a built-in name,
      or a YAML file that every node can read. ``policy`` is a ``.policy`` file, a shipped
      model's name, a controller's name (go-to-goal, apf, dwa, follow, random) or an
      :class:`rlnav.Policy`, resolved as ``rlnav eval --policy`` resolves it; a file's bytes are
      sent to the actors. ``shield`` as :func:`rlnav.evaluate`: None the scenario's follower
      shield (as ``rlnav eval``), False the policy alone, True requires the shield. Each actor
      runs its episodes through the library's run layer, the runner ``rlnav eval`` uses.
    - ``out``: writes ``episodes/epNNN/`` and ``metrics.json`` there as ``rlnav eval`` does: a
      directory that holds any file is refused (``FileExistsError``) unless ``force``, which
      replaces the earlier ``episodes`` (or ``records``, the layout before issue 28) and
      ``metrics.json`` once there are records to write
      (``rlnav._rlnav.RunDirectory``, the run-directory rule of the command line).
    - ``workers``: actors of one CPU each (default: the cluster's CPUs, at most one per
      episode), spread over the nodes; ``episodes_per_task`` how many episodes an actor runs per
      request (default: a quarter of an even share, so faster nodes take more).
    - An actor that cannot start within ``startup_timeout`` s (too few free CPUs), or no episode
      finishing for ``task_timeout`` s, is a :class:`ClusterError`; a scenario or policy that does
      not load on a worker, or an episode that raises, a :class:`WorkerError` naming the node. An
      actor whose node dies is restarted elsewhere and its episodes rerun (same seeds, same
      records); an actor that cannot be restarted leaves its episodes to the others.
      ``on_progress(done, total)`` is called on the driver as episodes arrive.
    - Ctrl-C (KeyboardInterrupt) stops the actors and writes the episodes that completed (their
      records under their own indices, and metrics.json over them, with ``out``), then raises
      :class:`Interrupted` holding them, as ``rlnav eval`` does. Actors write nothing to disk.
    """
    import ray

    import rlnav
    from rlnav import _rlnav

    if shield is not None and not isinstance(shield, bool):
        raise TypeError(f"shield: expected None, True or False, got {shield!r}")
    scenario = os.fspath(scenario)
    # The plan is the library's (rlnav eval's): it checks episodes and seeds before anything runs.
    plan = _rlnav.episode_plan(scenario, episodes, seeds)
    count = len(plan)
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)):
        raise TypeError(f"workers: expected an int, got {workers!r}")
    if episodes_per_task is not None and (isinstance(episodes_per_task, bool)
                                          or not isinstance(episodes_per_task, int)):
        raise TypeError(f"episodes_per_task: expected an int, got {episodes_per_task!r}")
    if episodes_per_task is not None and episodes_per_task < 1:
        raise ValueError(f"episodes_per_task: expected >= 1, got {episodes_per_task}")
    # The run directory rule of `rlnav eval` (rlnav/run/run_directory.h): a directory holding
    # files is refused unless force=True, and it is locked until the evaluation ends. An earlier
    # evaluation is replaced only once there are records to write (a Ctrl-C before the first
    # episode leaves it as it was).
    directory = None
    if out is not None:
        # The binding gets the path as given: pathlib would make "" the current directory.
        given = os.fspath(out)
        out = pathlib.Path(given)
        directory = _rlnav.RunDirectory(given, "reuse" if force else "refuse",
                                            list(OUTPUTS + LEGACY_OUTPUTS))
    try:
        source = _policy_source(policy)
        policy_name = source[0]
        connect(address)
        cpus = cluster_cpus()
        if workers is None:
            workers = max(1, cpus)
        if workers < 1:
            raise ValueError(f"workers: expected >= 1, got {workers}")
        workers = min(workers, count)

        started = time.monotonic()
        actor_class = ray.remote(_EvaluationWorker).options(
            num_cpus=1, max_restarts=3, max_task_retries=-1, scheduling_strategy="SPREAD"
        )
        source_ref = ray.put(source)
        actors = [actor_class.remote(scenario, source_ref, shield) for _ in range(workers)]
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
            interrupted = False

            def submit(actor: Any) -> None:
                if queue:
                    chunk = queue.pop()
                    in_flight[actor.run.remote(chunk)] = (actor, chunk)

            for actor in actors:  # two requests per actor hide the round trip
                submit(actor)
                submit(actor)
            # Ctrl-C: the episodes that completed are kept and written, as rlnav eval does.
            try:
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
                        # The actor is gone for good (Ray retries a request while it restarts the
                        # actor elsewhere, up to max_restarts): its episodes go to the other actors.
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
            except KeyboardInterrupt:
                interrupted = True
        finally:
            for a in actors:
                ray.kill(a)

        gather_started = time.monotonic()
        done = sorted(files)  # all episodes, or those that completed before Ctrl-C
        if interrupted and not done:
            # As rlnav eval: nothing completed, nothing written, and an earlier evaluation in `out`
            # is left as it was.
            raise Interrupted(
                f"interrupted before the first of {count} episodes completed; nothing written",
                Evaluation(metrics={}, metrics_json="", records=[], episodes=[],
                           episodes_per_node=per_node, seconds=time.monotonic() - started,
                           worker_cpu_seconds=worker_cpu, gather_seconds=0.0))
        scratch = None
        if out is None:
            scratch = tempfile.mkdtemp(prefix="rlnav-eval-")
            records_dir = pathlib.Path(scratch) / "episodes"
        else:
            records_dir = out / "episodes"
            for name in ("episodes",) + LEGACY_OUTPUTS:
                if (out / name).exists():
                    shutil.rmtree(out / name)
            # An earlier evaluation's metrics.json (force=True) goes with its records.
            (out / "metrics.json").unlink(missing_ok=True)
        try:
            records = []
            records_dir.mkdir(parents=True)
            for i in done:
                # Each record appears whole: written into a temporary sibling, renamed into place.
                final = records_dir / f"ep{i:03d}"
                partial = records_dir / f".ep{i:03d}.{os.getpid()}.0.tmp"
                partial.mkdir()
                for name, data in zip(RECORD_FILES, files[i]):
                    (partial / name).write_bytes(data)
                os.replace(partial, final)
                records.append(_rlnav.read_record(os.fspath(final)))
            metrics_json = _rlnav.metrics_json(records) if records else ""
            if out is not None and records:
                _write_atomically(out / "metrics.json", metrics_json)
        finally:
            if scratch is not None:
                shutil.rmtree(scratch, ignore_errors=True)
        evaluation = Evaluation(
            metrics=rlnav.metrics(records) if records else {},
            metrics_json=metrics_json,
            records=records,
            episodes=[(plan[i][0], plan[i][1]) for i in done],
            episodes_per_node=per_node,
            seconds=time.monotonic() - started,
            worker_cpu_seconds=worker_cpu,
            gather_seconds=time.monotonic() - gather_started,
        )
        if interrupted:
            where = f"; their records and metrics.json are in {os.fspath(out)!r}" if out else ""
            raise Interrupted(f"interrupted after {len(done)} of {count} episodes{where}",
                              evaluation)
        return evaluation
    finally:
        if directory is not None:
            directory.close()
