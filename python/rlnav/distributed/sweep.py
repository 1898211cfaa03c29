"""Training sweeps on Ray: each trial is the native trainer, ``rlnav train``, in a subprocess of a
one-CPU Ray task.

A trial writes into its own directory under ``storage`` (a path every node sees: a shared
filesystem on a real cluster): ``train/`` is the ``rlnav train --out`` directory with the trainer's
own checkpoint, ``eval/`` the ``rlnav eval`` of the final policy (Table 5.1 protocol). While the
trainer runs, the task reads its ``train_log.csv`` and reports every new episode (with its
evaluation score where the trainer evaluated) to the driver. If the node dies, Ray runs the task
again elsewhere, which continues the trainer from its last checkpoint with ``--resume``; since the
checkpoint holds the replay buffer, the resumed run is the uninterrupted run, bit for bit.

Why Ray tasks and not Ray Tune: a trial here is an external program that already checkpoints,
resumes exactly, evaluates and logs; what a grid of them needs from Ray is placement (one CPU per
trial), retry on another node after a failure, and a channel for the scores — which tasks
(``max_retries``) and one small actor give. Tune's additions (search algorithms, early-stopping
schedulers, its own checkpoint syncing) would either go unused by a fixed grid of seeds or, for
PBT/ASHA, need the trainer to be paused and mutated from Python, and Tune pulls pandas, pyarrow and
fsspec into the dependencies (``ray[tune]``).
"""

from __future__ import annotations

import csv
import ctypes
import dataclasses
import io
import itertools
import json
import math
import os
import pathlib
import shutil
import signal
import statistics
import subprocess
import time
from typing import Any, Callable, Iterable, Sequence

from rlnav.distributed._cluster import ClusterError, TrialError, connect, rlnav_cli


@dataclasses.dataclass(frozen=True)
class Trial:
    """One training: ``rlnav train SCENARIO --algo ALGO --seed SEED`` plus ``params``, each an
    ``rlnav train`` flag without its dashes and its value, e.g. ``{"batch": 256, "actor-lr":
    3e-4, "max-episodes": 500}`` (docs/agents.md). Trials that differ only in ``seed`` are one
    configuration of :func:`table`."""

    scenario: str
    algo: str
    seed: int
    params: tuple[tuple[str, Any], ...] = ()

    def __post_init__(self) -> None:
        params = self.params.items() if isinstance(self.params, dict) else self.params
        object.__setattr__(self, "params", tuple(sorted((str(k), v) for k, v in params)))
        object.__setattr__(self, "scenario", os.fspath(self.scenario))
        for key, _ in self.params:
            if key in ("algo", "seed", "out", "resume", "force", "threads", "quiet"):
                raise ValueError(f"params: {key!r} is set by the sweep, not a parameter")

    @property
    def config(self) -> tuple[str, str, tuple[tuple[str, Any], ...]]:
        """What identifies the trial's configuration, all but the seed."""
        return (self.scenario, self.algo, self.params)

    @property
    def name(self) -> str:
        """The trial's directory name: scenario, algorithm, parameters and seed."""
        parts = [pathlib.Path(self.scenario).stem, self.algo]
        parts += [f"{k}={v}" for k, v in self.params]
        parts.append(f"seed={self.seed}")
        return "_".join(p.replace("/", "-") for p in parts)

    def to_json(self) -> dict[str, Any]:
        return {"scenario": self.scenario, "algo": self.algo, "seed": self.seed,
                "params": dict(self.params)}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> "Trial":
        return cls(data["scenario"], data["algo"], int(data["seed"]), data.get("params", {}))

    def train_args(self) -> list[str]:
        args = ["train", self.scenario, "--algo", self.algo, "--seed", str(self.seed)]
        for key, value in self.params:
            args += [f"--{key}", str(value)]
        return args


def grid(
    scenarios: Iterable[str],
    algos: Iterable[str],
    seeds: Iterable[int],
    **params: Sequence[Any],
) -> list[Trial]:
    """Every combination of scenario × algorithm × hyper-parameters × seed. A keyword is an
    ``rlnav train`` flag with ``_`` for ``-`` and the values to try:
    ``grid(["navigation"], ["sac", "td3"], range(5), actor_lr=[1e-4, 3e-4])``."""
    keys = [k.replace("_", "-") for k in params]
    trials = []
    for scenario, algo, values in itertools.product(
        scenarios, algos, itertools.product(*params.values())
    ):
        for seed in seeds:
            trials.append(Trial(scenario, algo, int(seed), tuple(zip(keys, values))))
    return trials


@dataclasses.dataclass
class TrialResult:
    """A finished trial."""

    trial: Trial
    #: storage/<trial name>: train/ (rlnav train --out) and eval/ (rlnav eval of the policy)
    directory: pathlib.Path
    #: the final policy file
    policy: pathlib.Path
    #: train/summary.json
    summary: dict[str, Any]
    #: eval/metrics.json (Table 5.1 protocol of the scenario), or None without evaluation
    metrics: dict[str, Any] | None
    #: (episode, eval_score) of every evaluation during training, from train_log.csv
    eval_scores: list[tuple[int, float]]
    #: one entry per attempt: {"node": node id, "resumed_from": episode of the checkpoint or 0}
    attempts: list[dict[str, Any]]


class _Reports:
    """The channel from the trials to the driver: a Ray actor on the driver's node."""

    def __init__(self) -> None:
        self._events: list[dict[str, Any]] = []

    def put(self, event: dict[str, Any]) -> None:
        self._events.append(event)

    def drain(self) -> list[dict[str, Any]]:
        events, self._events = self._events, []
        return events


_PR_SET_PDEATHSIG = 1


def _die_with_parent() -> None:
    """In the trainer's process before exec: it is killed when the Ray worker that started it
    dies, as on a dead machine, so that no orphan trainer keeps writing into the trial's
    directory (and holding its lock) while the trial resumes elsewhere."""
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)


def _log_rows(path: pathlib.Path) -> list[dict[str, str]]:
    try:
        text = path.read_text()
    except FileNotFoundError:
        return []
    return list(csv.DictReader(io.StringIO(text)))


def _run_trial(
    trial: Trial,
    directory: str,
    cli: str | None,
    evaluate_policy: bool,
    reports: Any,
    poll_seconds: float,
    trial_timeout: float | None,
    threads: int,
) -> dict[str, Any]:
    """The Ray task of one trial (one attempt; Ray runs it again on another node if this one's
    node dies)."""
    import ray

    node = ray.get_runtime_context().get_node_id()
    program = cli or rlnav_cli()
    root = pathlib.Path(directory)
    train = root / "train"
    train.mkdir(parents=True, exist_ok=True)
    shutil.rmtree(root / "eval", ignore_errors=True)  # an earlier run's, made again at the end
    checkpoint = train / "checkpoint.rlckpt"
    args = [program, *trial.train_args(), "--out", str(train), "--threads", str(threads),
            "--quiet"]
    resumed_from = 0
    if checkpoint.is_file():
        args += ["--resume", str(checkpoint)]
        rows = _log_rows(train / "train_log.csv")
        resumed_from = int(rows[-1]["episode"]) if rows else 0
    elif any(train.iterdir()):
        args.append("--force")  # an attempt that died before its first checkpoint
    attempt = {"node": node, "resumed_from": resumed_from}
    with (root / "attempts.jsonl").open("a") as f:
        f.write(json.dumps(attempt) + "\n")
    reports.put.remote({"trial": trial.name, "event": "start", **attempt})
    stderr_path = root / "train_stderr.log"
    with stderr_path.open("ab") as stderr:
        process = subprocess.Popen(
            args, stdout=subprocess.DEVNULL, stderr=stderr, preexec_fn=_die_with_parent
        )
        started = time.monotonic()
        reported = resumed_from
        log_mtime = None
        while True:
            try:
                code = process.wait(timeout=poll_seconds)
            except subprocess.TimeoutExpired:
                code = None
            log = train / "train_log.csv"
            mtime = log.stat().st_mtime_ns if log.exists() else None
            if mtime != log_mtime:
                log_mtime = mtime
                for row in _log_rows(log):
                    episode = int(row["episode"])
                    if episode > reported:
                        reported = episode
                        score = float(row["eval_score"]) if row["eval_score"] else None
                        reports.put.remote({
                            "trial": trial.name, "event": "episode", "node": node,
                            "episode": episode, "reward": float(row["reward"]),
                            "eval_score": score,
                        })
            if code is not None:
                break
            if trial_timeout is not None and time.monotonic() - started > trial_timeout:
                process.kill()
                process.wait()
                raise TrialError(f"trial {trial.name}: rlnav train ran longer than "
                                 f"{trial_timeout:g} s on this attempt; killed [node {node[:8]}]")
    if code != 0:
        tail = stderr_path.read_text(errors="replace").strip().splitlines()[-5:]
        raise TrialError(
            f"trial {trial.name}: `{' '.join(args[1:])}` exited with {code}: "
            + " | ".join(tail) + f" [node {node[:8]}]"
        )
    summary = json.loads((train / "summary.json").read_text())
    result: dict[str, Any] = {"summary": summary, "policy": summary["model"], "metrics": None}
    if evaluate_policy:
        done = subprocess.run(
            [program, "eval", trial.scenario, "--policy", summary["model"], "--out",
             str(root / "eval"), "--force", "--no-images"],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
            preexec_fn=_die_with_parent,
        )
        if done.returncode != 0:
            raise TrialError(f"trial {trial.name}: rlnav eval of {summary['model']} exited with "
                             f"{done.returncode}: {done.stderr.strip()} [node {node[:8]}]")
        result["metrics"] = json.loads((root / "eval" / "metrics.json").read_text())
    reports.put.remote({"trial": trial.name, "event": "done", "node": node})
    return result


def sweep(
    trials: Sequence[Trial],
    storage: str | os.PathLike,
    *,
    address: str | None = None,
    cli: str | None = None,
    evaluate_policy: bool = True,
    cpus_per_trial: int = 1,
    max_retries: int = 3,
    on_report: Callable[[dict[str, Any]], None] | None = None,
    poll_seconds: float = 1.0,
    startup_timeout: float = 300.0,
    stall_timeout: float = 3600.0,
    trial_timeout: float | None = None,
) -> list[TrialResult]:
    """Runs ``trials`` on the cluster, one CPU each, and returns their results in order.

    - ``storage``: the directory of the trials (``storage/<trial.name>/``); every node must see
      it at this path. A trial already finished there is run again (``--force``) unless its
      checkpoint is there, which it continues from: a sweep stopped on the driver is continued by
      calling ``sweep`` again with the same arguments.
    - ``cpus_per_trial``: the Ray CPUs a trial takes; with 2 or more the trainer runs
      ``--threads 2`` (SAC's twin critics in parallel, bit-identical results; docs/agents.md),
      else ``--threads 1``.
    - ``cli``: the ``rlnav`` program on the workers (default: their ``$RLNAV_CLI``, else ``rlnav``
      on their PATH). ``evaluate_policy``: run ``rlnav eval`` on each final policy (Table 5.1
      protocol), for :func:`table`.
    - ``on_report(event)`` is called on the driver for every event as it arrives: ``{"trial",
      "event": "start", "node", "resumed_from"}``, ``{"event": "episode", "episode", "reward",
      "eval_score" (None between evaluations)}``, ``{"event": "done"}``.
    - A node that dies takes its trials' attempts with it; Ray runs each again (up to
      ``max_retries`` times) on a node with a free CPU, from the trial's last checkpoint.
    - A trial that fails (``rlnav train`` exits with an error: a bad flag, a scenario that does
      not load, ...) cancels the others and raises :class:`TrialError` with the trainer's message;
      no trial starting within ``startup_timeout`` s (no free CPU), or no report from any trial
      for ``stall_timeout`` s (trials waiting for a node that does not come back), raises
      :class:`ClusterError` and cancels the trials; an attempt running longer than
      ``trial_timeout`` s is killed and fails its trial.
    """
    import ray
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    connect(address)
    trials = list(trials)
    names = [t.name for t in trials]
    if len(set(names)) != len(names):
        raise ValueError("trials: two trials have the same name (the same configuration and seed)")
    storage = pathlib.Path(storage).resolve()
    storage.mkdir(parents=True, exist_ok=True)
    for t in trials:
        (storage / t.name).mkdir(exist_ok=True)
        (storage / t.name / "trial.json").write_text(json.dumps(t.to_json(), indent=1) + "\n")
    reports = ray.remote(_Reports).options(
        num_cpus=0,
        scheduling_strategy=NodeAffinitySchedulingStrategy(
            ray.get_runtime_context().get_node_id(), soft=False),
    ).remote()
    if cpus_per_trial < 1:
        raise ValueError(f"cpus_per_trial: expected >= 1, got {cpus_per_trial}")
    task = ray.remote(_run_trial).options(
        num_cpus=cpus_per_trial, max_retries=max_retries, retry_exceptions=False
    )
    threads = min(2, cpus_per_trial)
    refs = {
        task.remote(t, str(storage / t.name), cli, evaluate_policy, reports, poll_seconds,
                    trial_timeout, threads): i
        for i, t in enumerate(trials)
    }
    started = time.monotonic()
    any_started = False
    last_event = started

    def deliver() -> None:
        nonlocal any_started, last_event
        for event in ray.get(reports.drain.remote(), timeout=60):
            any_started = True
            last_event = time.monotonic()
            if on_report is not None:
                on_report(event)

    try:
        while refs:
            done, _ = ray.wait(list(refs), num_returns=1, timeout=poll_seconds)
            deliver()
            for ref in done:
                i = refs.pop(ref)
                try:
                    ray.get(ref)
                except ray.exceptions.RayTaskError as e:
                    cause = e.cause if getattr(e, "cause", None) is not None else e
                    if isinstance(cause, TrialError):
                        raise TrialError(str(cause)) from e
                    raise TrialError(f"trial {trials[i].name} raised on its worker: "
                                     f"{type(cause).__name__}: {cause}") from e
                except ray.exceptions.RayError as e:
                    raise TrialError(f"trial {trials[i].name} failed after {max_retries} "
                                     f"retries: {e}") from e
            if not any_started and time.monotonic() - started > startup_timeout:
                raise ClusterError(
                    f"no trial started within {startup_timeout:g} s: the cluster has "
                    f"{ray.cluster_resources().get('CPU', 0):g} CPUs, "
                    f"{ray.available_resources().get('CPU', 0):g} free (a trial needs "
                    f"{cpus_per_trial})"
                )
            if any_started and time.monotonic() - last_event > stall_timeout:
                raise ClusterError(
                    f"no report from any of the {len(refs)} unfinished trials for "
                    f"{stall_timeout:g} s (the cluster has "
                    f"{ray.available_resources().get('CPU', 0):g} free CPUs)"
                )
        deliver()
    finally:
        for ref in refs:
            ray.cancel(ref, force=True)
        ray.kill(reports)

    return [_result(t, storage / t.name) for t in trials]


def _result(trial: Trial, root: pathlib.Path) -> TrialResult:
    """A finished trial's result, from the files in its directory."""
    summary = json.loads((root / "train" / "summary.json").read_text())
    metrics_path = root / "eval" / "metrics.json"
    rows = _log_rows(root / "train" / "train_log.csv")
    attempts = [json.loads(line) for line in
                (root / "attempts.jsonl").read_text().splitlines() if line]
    return TrialResult(
        trial=trial,
        directory=root,
        policy=pathlib.Path(summary["model"]),
        summary=summary,
        metrics=json.loads(metrics_path.read_text()) if metrics_path.is_file() else None,
        eval_scores=[(int(r["episode"]), float(r["eval_score"])) for r in rows
                     if r["eval_score"]],
        attempts=attempts,
    )


def load_results(storage: str | os.PathLike) -> list[TrialResult]:
    """The results of the finished trials of a sweep's ``storage`` directory (each
    ``<trial>/trial.json`` with a ``train/summary.json``), in name order; on any machine that
    sees the directory, without Ray. Trials still running or never finished are left out."""
    results = []
    for trial_json in sorted(pathlib.Path(storage).glob("*/trial.json")):
        root = trial_json.parent
        if (root / "train" / "summary.json").is_file():
            results.append(_result(Trial.from_json(json.loads(trial_json.read_text())), root))
    return results


#: The Table 5.1 columns: (heading, metrics.json key or summary key, scale).
TABLE_COLUMNS = (
    ("success (%)", "success_rate", 100.0),
    ("avg. reward", "reward_mean", 1.0),
    ("reward std", "reward_std", 1.0),
    ("settling time (s)", "settling_time_mean", 1.0),
    ("final distance (m)", "final_distance_mean", 1.0),
    ("threshold episode", "threshold_episode", 1.0),
)


def _mean_std(values: list[float]) -> tuple[float, float, int]:
    """Mean and sample standard deviation (n - 1, as the metrics' reward_std) over the values
    that are defined; NaN where too few are."""
    defined = [v for v in values if v is not None and not math.isnan(v)]
    mean = statistics.fmean(defined) if defined else math.nan
    std = statistics.stdev(defined) if len(defined) >= 2 else math.nan
    return mean, std, len(defined)


def table(results: Sequence[TrialResult]) -> list[dict[str, Any]]:
    """Table 5.1's columns per configuration (scenario, algorithm, parameters), as mean and
    standard deviation over its seeds: one dict per configuration, in order of first appearance,
    with ``scenario``, ``algo``, ``params``, ``seeds`` and for every :data:`TABLE_COLUMNS` key a
    ``(mean, std, n)`` tuple, n the seeds where the value is defined (a seed without a successful
    episode has no settling time; one that never reached the stop score no threshold episode).
    Needs the sweep's evaluation (``evaluate_policy=True``)."""
    groups: dict[Any, list[TrialResult]] = {}
    for r in results:
        if r.metrics is None:
            raise ValueError(f"table: trial {r.trial.name} has no evaluation "
                             "(run the sweep with evaluate_policy=True)")
        groups.setdefault(r.trial.config, []).append(r)
    rows = []
    for (scenario, algo, params), members in groups.items():
        row: dict[str, Any] = {"scenario": scenario, "algo": algo, "params": dict(params),
                               "seeds": [m.trial.seed for m in members]}
        for _, key, scale in TABLE_COLUMNS:
            if key == "threshold_episode":
                values = [float(m.summary["threshold_episode"])
                          if m.summary["outcome"] == "threshold_reached" else math.nan
                          for m in members]
            else:
                values = [math.nan if m.metrics[key] is None else scale * m.metrics[key]
                          for m in members]
            row[key] = _mean_std(values)
        rows.append(row)
    return rows


def table_markdown(rows: Sequence[dict[str, Any]]) -> str:
    """The rows of :func:`table` as a markdown table, each cell ``mean ± std`` (``—`` where no
    seed gives a value, no ± for one seed), with the number of seeds; a scenario file is named
    by its stem."""

    def cell(value: tuple[float, float, int], digits: int) -> str:
        mean, std, n = value
        if n == 0:
            return "—"
        if n == 1 or math.isnan(std):
            return f"{mean:.{digits}f}"
        return f"{mean:.{digits}f} ± {std:.{digits}f}"

    digits = {"success_rate": 1, "final_distance_mean": 4, "threshold_episode": 0}
    head = "| scenario | algorithm | parameters | seeds | " + " | ".join(
        h for h, _, _ in TABLE_COLUMNS) + " |"
    lines = [head, "|" + "---|" * (4 + len(TABLE_COLUMNS))]
    for row in rows:
        params = ", ".join(f"{k}={v}" for k, v in row["params"].items()) or "—"
        cells = [cell(row[key], digits.get(key, 2)) for _, key, _ in TABLE_COLUMNS]
        scenario = pathlib.Path(row["scenario"]).stem
        lines.append(f"| {scenario} | {row['algo']} | {params} | {len(row['seeds'])} | "
                     + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
