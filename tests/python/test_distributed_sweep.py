"""rlnav.distributed.sweep on the local 2-node Ray cluster: 4 `rlnav train` trials, a worker node
killed in the middle, every trial finishing, the resumed one's policy byte for byte the
uninterrupted run's; a failing trial is a clear error; the Table 5.1 columns over seeds."""

import math
import pathlib
import statistics
import subprocess
import sys
import threading
import time

import pytest

DATA = pathlib.Path(__file__).resolve().parent / "data"
SCENARIO = str(DATA / "sweep_navigation.yaml")
EPISODES = 150  # about 10 s per trial on a free core


def local_train(rlnav_cli, trial, out):
    subprocess.run(
        [str(rlnav_cli), *trial.train_args(), "--out", str(out), "--threads", "1", "--quiet"],
        check=True, capture_output=True, timeout=900,
    )
    return out


def first_attempt_trainers(trial_directory, wait=10.0):
    """The pids of `rlnav train` processes writing into the trial's directory without --resume
    (its first attempt), once they are gone or after `wait` seconds."""
    out = str(trial_directory / "train")
    deadline = time.monotonic() + wait
    while True:
        alive = []
        for proc in pathlib.Path("/proc").iterdir():
            try:
                argv = (proc / "cmdline").read_bytes().split(b"\0")
            except (OSError, ValueError):
                continue
            args = [a.decode(errors="replace") for a in argv]
            if "train" in args and out in args and "--resume" not in args:
                alive.append(int(proc.name))
        if not alive or time.monotonic() > deadline:
            return alive
        time.sleep(0.2)


def log_without_wall_time(path):
    return [line.rsplit(",", 1)[0] for line in path.read_text().splitlines()]


def test_a_killed_node_s_trial_resumes_elsewhere_and_ends_as_if_never_interrupted(
        ray_cluster, rlnav_cli, tmp_path):
    import rlnav.distributed as rd

    trials = rd.grid([SCENARIO], ["sac", "td3"], seeds=[1, 2], max_episodes=[EPISODES])
    assert len(trials) == 4
    killed = {}
    first_attempts = []  # trainers of the killed trial's first attempt still alive after the kill
    events = []
    lock = threading.Lock()

    def on_report(event):
        with lock:
            events.append(event)
        # The first trial past episode 20 loses its node: kill it, and add a fresh node as an
        # autoscaler would (the other node is busy with its own trial).
        if not killed and event["event"] == "episode" and event["episode"] >= 20:
            node = next(n for n in ray_cluster.workers if n.node_id == event["node"])
            killed.update(trial=event["trial"], node=event["node"], episode=event["episode"])
            ray_cluster.remove_worker(node)
            first_attempts.extend(first_attempt_trainers(tmp_path / "sweep" / event["trial"]))
            ray_cluster.add_worker()

    results = rd.sweep(trials, tmp_path / "sweep", on_report=on_report, poll_seconds=0.5)
    assert killed, "no trial got to episode 20 while the test watched"
    assert [r.trial for r in results] == trials
    for r in results:
        assert r.summary["outcome"] == "episode_limit"
        assert r.summary["episodes"] == EPISODES
        assert r.policy.is_file()
        assert r.metrics["episodes"] == 10  # the Table 5.1 protocol of navigation
        assert [e for e, _ in r.eval_scores] == list(range(5, EPISODES + 1, 5))
    # Scores arrived while the trials ran, not only at the end.
    evaluated = [e for e in events if e["event"] == "episode" and e["eval_score"] is not None]
    assert len(evaluated) >= 4 * (EPISODES // 5) - 4

    # The trainer died with its node's worker (PR_SET_PDEATHSIG), as with a dead machine.
    assert first_attempts == [], first_attempts
    resumed = next(r for r in results if r.trial.name == killed["trial"])
    assert len(resumed.attempts) == 2, resumed.attempts
    first, second = resumed.attempts
    assert first["node"] == killed["node"] and first["resumed_from"] == 0
    assert second["node"] != killed["node"]
    # It went on from its last checkpoint (one per episode; the log the driver had read when it
    # killed the node is written with the checkpoint), neither from scratch nor from the end.
    assert killed["episode"] <= second["resumed_from"] < EPISODES
    for r in results:
        if r is not resumed:
            assert len(r.attempts) == 1, (r.trial.name, r.attempts)

    reference = local_train(rlnav_cli, resumed.trial, tmp_path / "reference")
    policy = reference / resumed.policy.name
    assert resumed.policy.read_bytes() == policy.read_bytes()
    assert log_without_wall_time(resumed.directory / "train" / "train_log.csv") == \
        log_without_wall_time(reference / "train_log.csv")
    # And a trial with another seed is another run (the comparison above could not pass blindly).
    other = next(r for r in results if r.trial.algo == resumed.trial.algo and r is not resumed)
    assert other.policy.read_bytes() != policy.read_bytes()

    rows = rd.table(results)
    assert [(row["algo"], row["seeds"]) for row in rows] == [("sac", [1, 2]), ("td3", [1, 2])]
    for row in rows:
        members = [r for r in results if r.trial.algo == row["algo"]]
        rewards = [r.metrics["reward_mean"] for r in members]
        assert row["reward_mean"] == (statistics.fmean(rewards), statistics.stdev(rewards), 2)
    markdown = rd.table_markdown(rows)
    assert "| sweep_navigation | sac | max-episodes=150 | 2 |" in markdown

    # The storage directory alone gives the same results and table, without Ray.
    loaded = rd.load_results(tmp_path / "sweep")
    assert sorted(r.trial.name for r in loaded) == sorted(t.name for t in trials)
    by_name = {r.trial.name: r for r in results}
    for r in loaded:
        assert (r.trial, r.metrics, r.summary, r.attempts) == (
            by_name[r.trial.name].trial, by_name[r.trial.name].metrics,
            by_name[r.trial.name].summary, by_name[r.trial.name].attempts)
    shell = subprocess.run([sys.executable, "-m", "rlnav.distributed", "table",
                            str(tmp_path / "sweep")], capture_output=True, text=True, timeout=60)
    assert shell.returncode == 0, shell.stderr
    assert shell.stdout == markdown


def test_a_trial_that_fails_is_a_clear_error_on_the_driver(ray_cluster, tmp_path):
    import rlnav.distributed as rd

    bad_flag = rd.Trial(SCENARIO, "sac", 1, {"batch": 0, "max-episodes": 2})
    with pytest.raises(rd.TrialError, match=r"exited with 2: .*--batch: training\.batch_size: "
                                            r"expected"):
        rd.sweep([bad_flag], tmp_path / "a", evaluate_policy=False)
    missing = rd.Trial(str(tmp_path / "missing.yaml"), "sac", 1)
    with pytest.raises(rd.TrialError, match="missing.yaml: cannot read file"):
        rd.sweep([missing], tmp_path / "b")
    no_program = rd.Trial(SCENARIO, "sac", 1, {"max-episodes": 2})
    with pytest.raises(rd.TrialError, match="FileNotFoundError"):
        rd.sweep([no_program], tmp_path / "c", cli=str(tmp_path / "no-rlnav"))
    with pytest.raises(ValueError, match="set by the sweep"):
        rd.Trial(SCENARIO, "sac", 1, {"resume": "x"})


def test_a_trial_the_cluster_cannot_place_is_a_clear_error_after_the_startup_timeout(
        ray_cluster, tmp_path):
    import rlnav.distributed as rd

    start = time.monotonic()
    with pytest.raises(rd.ClusterError, match=r"no trial started within 3 s: the cluster has 2 "
                                              r"CPUs, 2 free \(a trial needs 3\)"):
        rd.sweep([rd.Trial(SCENARIO, "sac", 1, {"max-episodes": 2})], tmp_path,
                 cpus_per_trial=3, startup_timeout=3)
    assert time.monotonic() - start < 30
    with pytest.raises(ValueError, match="cpus_per_trial"):
        rd.sweep([], tmp_path, cpus_per_trial=0)


def test_table_means_and_sample_stds_over_seeds(tmp_path):
    import rlnav.distributed as rd

    def result(algo, seed, success, reward, settling, reached):
        metrics = {"success_rate": success, "reward_mean": reward, "reward_std": 1.0 + seed,
                   "settling_time_mean": settling, "final_distance_mean": 0.1 * seed}
        summary = {"outcome": "threshold_reached" if reached else "episode_limit",
                   "threshold_episode": 100 * seed if reached else 0}
        return rd.TrialResult(rd.Trial("navigation", algo, seed), tmp_path, tmp_path, summary,
                              metrics, [], [])

    results = [result("sac", 1, 1.0, 510.0, 4.0, True), result("sac", 2, 0.8, 480.0, 5.0, True),
               result("sac", 3, 0.0, -90.0, None, False), result("ddpg", 1, 0.0, -98.0, None,
                                                                   False)]
    sac, ddpg = rd.table(results)
    assert sac["success_rate"] == (60.0, statistics.stdev([100.0, 80.0, 0.0]), 3)
    assert sac["reward_mean"][0] == pytest.approx(300.0)
    assert sac["settling_time_mean"] == (4.5, statistics.stdev([4.0, 5.0]), 2)
    assert sac["threshold_episode"] == (150.0, statistics.stdev([100.0, 200.0]), 2)
    assert math.isnan(ddpg["reward_mean"][1]) and ddpg["reward_mean"][:1] == (-98.0,)
    text = rd.table_markdown([sac, ddpg])
    assert "| navigation | sac | — | 3 | 60.0 ± 52.9 | 300.00 ± 338.08 |" in text
    assert "| navigation | ddpg | — | 1 | 0.0 | -98.00 | 2.00 | — | 0.1000 | — |" in text
    with pytest.raises(ValueError, match="no evaluation"):
        rd.table([rd.TrialResult(rd.Trial("navigation", "sac", 1), tmp_path, tmp_path, {}, None,
                                 [], [])])
