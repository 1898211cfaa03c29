"""rlnav.distributed.train_apex and collect on the local 2-node Ray cluster: a remote collector's
transitions are bit for bit a local one's for the same seed and weights, and real env steps; an
Ape-X run logs, evaluates, pushes weights and stops as documented; bad input is a clear error on
the driver."""

import csv
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]

KEYS = ("observations", "actions", "rewards", "next_observations", "terminated", "truncated",
        "episode_returns", "episode_lengths", "episode_first_observations",
        "episode_first_actions")


def two_weight_versions(scenario):
    """The initial actor of a learner and the one after 5 updates on random transitions."""
    from rlnav import _rlnav

    learner = _rlnav.SacLearner(scenario, seed=3, batch_size=64)
    first = learner.policy_bytes()
    t = _rlnav.SacCollector(scenario, 99, 4, 10**6).collect(40)
    learner.add(t["observations"], t["actions"], t["rewards"], t["next_observations"],
                t["terminated"])
    assert learner.update(5)["updates"] == 5
    second = learner.policy_bytes()
    assert first != second
    return first, second


def test_a_remote_collector_gives_a_local_one_s_transitions_bit_for_bit(ray_cluster):
    import rlnav
    import rlnav.distributed as rd
    from rlnav import _rlnav

    w0, w1 = two_weight_versions("leader_train")
    steps, envs, seed = 110, 3, 12345
    local = _rlnav.SacCollector("leader_train", seed, envs, 20)
    expected = []
    for w in (w0, w1, None):
        if w is not None:
            local.set_policy(w)
        expected.append(local.collect(steps))
    remote = rd.collect("leader_train", [w0, w1, None], steps, seed=seed, num_envs=envs,
                        random_actions=20)
    assert len(remote) == 3
    for got, want in zip(remote, expected):
        for key in KEYS:
            assert got[key].dtype == want[key].dtype, key
            assert got[key].shape == want[key].shape, key
            assert got[key].tobytes() == want[key].tobytes(), key
    # Leader episodes are 300 steps: 330 steps of 3 envs end 3 of them, all by a limit or a
    # collision; with the weights changed after 110 steps, actions differ from the first ones'.
    assert sum(len(r["episode_returns"]) for r in remote) >= 3
    other = rd.collect("leader_train", [w0], steps, seed=seed + 1, num_envs=envs,
                       random_actions=20)
    assert other[0]["actions"].tobytes() != remote[0]["actions"].tobytes()

    # Independently: env 1's transitions are what the scenario's env gives for those actions,
    # reset with the collector's seed + 1 and, after an ending, reset again without a seed.
    env = rlnav.RlnavEnv("leader_train")
    obs, _ = env.reset(seed=seed + 1)
    returns = []
    total = 0.0
    for t in remote:
        for k in range(1, len(t["rewards"]), envs):
            assert np.array_equal(t["observations"][k], obs)
            obs, reward, terminated, truncated, _ = env.step(t["actions"][k])
            assert t["rewards"][k] == reward
            assert np.array_equal(t["next_observations"][k], obs)
            assert (t["terminated"][k], t["truncated"][k]) == (terminated, truncated)
            total += reward
            if terminated or truncated:
                returns.append(total)
                total = 0.0
                obs, _ = env.reset()
    assert returns  # env 1 ended at least one episode
    ended = [r for t in remote for r, i in zip(t["episode_returns"], episode_envs(t, envs))
             if i == 1]
    assert ended == returns


def episode_envs(t, envs):
    """The env index of every episode ending in a batch, in the batch's order."""
    done = np.flatnonzero(t["terminated"] | t["truncated"])
    return [int(k % envs) for k in done]


def read_log(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_an_apex_run_on_two_collectors_logs_evaluates_and_pushes_weights(ray_cluster, tmp_path):
    import rlnav
    import rlnav.distributed as rd

    events = []
    result = rd.train_apex("navigation", 2, out=tmp_path / "run", seed=4, envs_per_collector=2,
                           steps_per_request=16, push_every=10, batch_size=64,
                           max_episodes=12, eval_every=6, on_progress=events.append)
    assert result.outcome == "episode_limit"
    assert result.episodes == 12 and len(events) == 12
    assert all(n > 0 for n in result.steps_per_collector)  # both collectors worked
    assert result.env_steps == sum(result.steps_per_collector)
    # One update per env step at most (updates_per_step=1), and the weights pushed every 10.
    assert 0 < result.updates <= result.env_steps
    # ... and the collectors held back when two requests each ahead of the learner (after the
    # 512 warm-up steps): requests of 16 steps of 2 envs, at most one more in flight.
    assert result.env_steps <= 512 + result.updates + 2 * 2 * 32 + 32
    assert result.weight_pushes == result.updates // 10
    assert result.mean_weight_lag >= 0
    names = sorted(p.name for p in (tmp_path / "run").iterdir())
    assert names == ["apex_state.json", "best.policy", "checkpoint.rlckpt",
                     "navigation_sac.policy", "summary.json", "train_log.csv"]

    rows = read_log(tmp_path / "run" / "train_log.csv")
    assert [int(r["episode"]) for r in rows] == list(range(1, 13))
    rewards = [float(r["reward"]) for r in rows]
    for k, r in enumerate(rows):  # navigation's SAC window is 100: the mean so far
        assert float(r["running_average"]) == pytest.approx(sum(rewards[:k + 1]) / (k + 1),
                                                            rel=1e-12)
    scored = [(int(r["episode"]), float(r["eval_score"])) for r in rows if r["eval_score"]]
    assert [e for e, _ in scored] == [6, 12]
    assert [(e, s) for e, _, _, _, s in result.eval_scores] == scored
    # The run's episodes are the collectors' ended episodes: their steps are env steps received.
    assert sum(int(r["steps"]) for r in rows) <= result.env_steps

    # The last evaluation is the trainer's protocol run on the final policy, recomputed here:
    # 10 deterministic episodes with seeds 1000000 + i.
    policy = rlnav.load_policy(str(result.policy))
    env = rlnav.RlnavEnv("navigation")
    total = 0.0
    for i in range(10):
        obs, _ = env.reset(seed=1_000_000 + i)
        while True:
            obs, reward, terminated, truncated, _ = env.step(policy.act(obs))
            total += reward
            if terminated or truncated:
                break
    assert total / 10 == scored[-1][1]
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["outcome"] == "episode_limit"
    assert summary["steps"] == result.env_steps and summary["updates"] == result.updates
    assert summary["collectors"] == 2


def test_an_apex_run_stops_at_the_stop_score(ray_cluster, tmp_path):
    import rlnav.distributed as rd

    result = rd.train_apex("navigation", 1, out=tmp_path, envs_per_collector=2, batch_size=64,
                           eval_every=2, stop_score=-1e12, steps_per_request=8)
    assert (result.outcome, result.episodes, result.threshold_episode) == (
        "threshold_reached", 2, 2)
    assert result.threshold_seconds <= result.seconds
    with pytest.raises(FileExistsError, match="already holds files.*force=True"):
        rd.train_apex("navigation", 1, out=tmp_path, max_episodes=1)


def test_a_scenario_that_fails_to_load_on_a_collector(ray_cluster, tmp_path, monkeypatch):
    """The driver finds the encoder in its $RLNAV_MODEL_DIR, the workers (started without it)
    do not: a WorkerError with the worker's message."""
    import rlnav.distributed as rd

    models = tmp_path / "models"
    models.mkdir()
    shutil.copy(ROOT / "models" / "encoder.rlnn", models / "driver_only_encoder.rlnn")
    monkeypatch.setenv("RLNAV_MODEL_DIR", str(models))
    scenario = tmp_path / "leader.yaml"
    scenario.write_text(f"base: {ROOT / 'scenarios' / 'leader_train.yaml'}\n"
                        "encoder: {kind: lstm, model: driver_only_encoder.rlnn}\n")
    with pytest.raises(rd.WorkerError, match=r"failed to load on a collector: ValueError: .*"
                                             r"driver_only_encoder\.rlnn.*\[worker \d+ on "
                                             r"127\.0\.0\.1, node [0-9a-f]{8}\]$"):
        rd.train_apex(scenario, 2, out=tmp_path / "run", max_episodes=1)
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"base: {ROOT / 'scenarios' / 'navigation.yaml'}\nconfig:\n  max_stepz: 1\n")
    with pytest.raises(ValueError, match=r"bad\.yaml:3:3: config\.max_stepz: unknown key"):
        rd.train_apex(bad, 1, out=tmp_path / "run", max_episodes=1)
    with pytest.raises(ValueError, match="collectors: expected >= 1, got 0"):
        rd.train_apex("navigation", 0, out=tmp_path / "run")


def test_more_collectors_than_cpus_is_a_clear_error_after_the_startup_timeout(ray_cluster,
                                                                               tmp_path):
    import ray

    import rlnav.distributed as rd

    # 8 s: long enough for the two actors that can start on a loaded machine too (with 3 s, 2 of
    # 3 were once reported missing while a build ran beside the tests).
    with pytest.raises(rd.ClusterError, match=r"1 of 3 collector actors \(1 CPU each\) did not "
                                              r"start within 8 s; the cluster has 2 CPUs"):
        rd.train_apex("navigation", 3, out=tmp_path, startup_timeout=8)
    # The actors were killed: the whole cluster is free again (Ray frees them asynchronously).
    deadline = time.monotonic() + 20
    while ray.available_resources().get("CPU", 0) != 2 and time.monotonic() < deadline:
        time.sleep(0.2)
    assert ray.available_resources().get("CPU", 0) == 2


def test_an_unreachable_cluster_address_is_a_clear_error_at_once(tmp_path):
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(f"""
        import time, rlnav.distributed as rd
        t = time.monotonic()
        try:
            rd.train_apex("navigation", 2, out={str(tmp_path)!r}, address="127.0.0.1:{port}")
        except rd.ClusterError as e:
            print("ClusterError", e, round(time.monotonic() - t, 1))
    """)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert f"no Ray cluster at '127.0.0.1:{port}': Connection refused" in done.stdout
    assert float(done.stdout.split()[-1]) < 10


# Resume and collector restarts (train_apex(resume=True), max_collector_restarts).

SMALL = dict(seed=4, envs_per_collector=2, steps_per_request=16, push_every=10, batch_size=64,
             eval_every=3)


class RecordedStarts:
    """apex._remote_collectors, recording the seeds and random actions of every start."""

    def __init__(self, monkeypatch):
        from rlnav.distributed import apex

        self.calls = []
        real = apex._remote_collectors

        def recording(scenario, seeds, num_envs, random_actions, startup_timeout):
            self.calls.append((list(seeds), list(random_actions)))
            return real(scenario, seeds, num_envs, random_actions, startup_timeout)

        monkeypatch.setattr(apex, "_remote_collectors", recording)


@pytest.fixture(scope="module")
def interrupted_run(ray_cluster, tmp_path_factory):
    """A 2-collector navigation run stopped by max_episodes after 6 episodes (evaluations at 3
    and 6): its directory (copy it before changing it), result and collector starts."""
    import rlnav.distributed as rd

    with pytest.MonkeyPatch.context() as mp:
        starts = RecordedStarts(mp)
        run = tmp_path_factory.mktemp("apex") / "run"
        result = rd.train_apex("navigation", 2, out=run, max_episodes=6, **SMALL)
    return run, result, starts.calls


def test_a_resumed_run_continues_its_log_counts_evaluations_and_best(interrupted_run, tmp_path,
                                                                     monkeypatch):
    import rlnav.distributed as rd
    from rlnav import _rlnav

    source, first, first_starts = interrupted_run
    run = tmp_path / "run"
    shutil.copytree(source, run)
    assert (first.outcome, first.episodes, first.resumes) == ("episode_limit", 6, 0)
    first_log = (run / "train_log.csv").read_text().splitlines()
    first_best = (run / "best.policy").read_bytes()
    first_state = json.loads((run / "apex_state.json").read_text())
    best_score = max(s for *_, s in first.eval_scores)
    assert [e for e, *_ in first.eval_scores] == [3, 6]

    # Every evaluation of the resumed part scores below the first part's: best must not move.
    class LowScores(_rlnav.SacLearner):
        def evaluate(self):
            return -1e9

    monkeypatch.setattr(_rlnav, "SacLearner", LowScores)
    starts = RecordedStarts(monkeypatch)
    second = rd.train_apex("navigation", 2, out=run, max_episodes=12, resume=True, **SMALL)
    # max_episodes counts the whole run: 6 more episodes, numbered 7-12.
    assert (second.outcome, second.episodes, second.resumes) == ("episode_limit", 12, 1)
    log = (run / "train_log.csv").read_text().splitlines()
    assert log[:7] == first_log[:7]  # the header and episodes 1-6, byte for byte
    rows = read_log(run / "train_log.csv")
    assert [int(r["episode"]) for r in rows] == list(range(1, 13))
    rewards = [float(r["reward"]) for r in rows]
    for k in range(6, 12):  # the running average (window 100) goes on over episodes 1-6
        assert float(rows[k]["running_average"]) == pytest.approx(sum(rewards[:k + 1]) / (k + 1),
                                                                  rel=1e-12)
    walls = [float(r["wall_time"]) for r in rows]
    assert walls == sorted(walls) and second.seconds > first.seconds >= walls[5]
    # The evaluation history goes on, and the best score and best.policy stay the first part's.
    assert second.eval_scores[:2] == first.eval_scores
    assert [(e, s) for e, _, _, _, s in second.eval_scores[2:]] == [(9, -1e9), (12, -1e9)]
    assert (run / "best.policy").read_bytes() == first_best
    summary = json.loads((run / "summary.json").read_text())
    assert summary["best_eval_score"] == best_score and summary["resumes"] == 1
    # Env steps, updates and weight pushes go on from the checkpoint's: the pushes stay one per
    # 10 updates over the whole run, and the collectors stay held back by the learner.
    assert second.env_steps > first.env_steps and second.updates > first.updates
    assert second.eval_scores[2][1] > first.env_steps and second.eval_scores[2][2] > first.updates
    assert second.weight_pushes == second.updates // 10
    assert second.env_steps <= 512 + second.updates + 2 * 2 * 32 + 32
    assert sum(second.steps_per_collector) == second.env_steps == summary["steps"]
    # The warm-up's 512 random actions were taken once, and the resumed collectors have seeds
    # of their own.
    assert first_starts == [([rd.apex.collector_seed(4, j) for j in range(2)], [256, 256])]
    assert starts.calls == [([rd.apex.collector_seed(4, j, 1) for j in range(2)], [0, 0])]
    assert not set(starts.calls[0][0]) & set(first_starts[0][0])
    # The state file: the new generation, and the checkpoint's before it as it was.
    state = json.loads((run / "apex_state.json").read_text())
    assert state["previous"] == first_state["current"]
    assert state["current"]["generation"] == first_state["current"]["generation"] + 1
    assert (state["current"]["episodes"], state["current"]["updates"]) == (12, second.updates)

    # max_seconds counts the whole run too: a limit already passed ends the call at once,
    # without collectors.
    third = rd.train_apex("navigation", 2, out=run, max_episodes=100,
                          max_seconds=second.seconds / 2, resume=True, **SMALL)
    assert (third.outcome, third.episodes, third.env_steps, third.resumes) == (
        "wall_time_limit", 12, second.env_steps, 2)
    assert len(starts.calls) == 1
    assert read_log(run / "train_log.csv") == rows


def test_a_state_file_one_checkpoint_ahead_resumes_from_the_checkpoint(interrupted_run,
                                                                       tmp_path):
    """A crash between the state file and the checkpoint leaves a state one generation ahead:
    its previous generation is the checkpoint's. Lost episodes leave the log."""
    import rlnav.distributed as rd

    source, first, _ = interrupted_run
    run = tmp_path / "run"
    shutil.copytree(source, run)
    state = json.loads((run / "apex_state.json").read_text())
    ahead = dict(state["current"], generation=state["current"]["generation"] + 1, episodes=7,
                 env_steps=10**6)
    (run / "apex_state.json").write_text(json.dumps({**state, "current": ahead,
                                                     "previous": state["current"]}))
    with open(run / "train_log.csv", "a") as f:  # a row logged after the checkpoint
        f.write("7,10,1,1,,0,,,,99\n")
    result = rd.train_apex("navigation", 2, out=run, max_episodes=6, resume=True, **SMALL)
    assert (result.outcome, result.episodes, result.env_steps) == (
        "episode_limit", 6, first.env_steps)
    assert [int(r["episode"]) for r in read_log(run / "train_log.csv")] == list(range(1, 7))
    # The state file and the checkpoint of the new generation, paired again.
    state = json.loads((run / "apex_state.json").read_text())
    assert state["current"]["generation"] == ahead["generation"] + 1


def test_resume_refusals(interrupted_run, tmp_path):
    import rlnav.distributed as rd

    source, _, _ = interrupted_run
    run = tmp_path / "run"
    shutil.copytree(source, run)
    with pytest.raises(FileNotFoundError, match=r"resume: '.*empty' holds no train_apex run to "
                                                r"resume \(no checkpoint.rlckpt and no "
                                                r"apex_state.json\)"):
        rd.train_apex("navigation", 1, out=tmp_path / "empty", resume=True)
    with pytest.raises(ValueError, match=r"holds a run of scenario 'navigation' with seed 4, not "
                                         r"of scenario 'navigation' with seed 5 \(this call's\)"):
        rd.train_apex("navigation", 1, out=run, seed=5, resume=True)
    with pytest.raises(ValueError, match=r"holds a run of scenario 'navigation' with seed 4, not "
                                         r"of scenario 'leader_train' with seed 4"):
        rd.train_apex("leader_train", 1, out=run, seed=4, resume=True)
    with pytest.raises(ValueError, match="force=True replaces .* pass one"):
        rd.train_apex("navigation", 1, out=run, seed=4, resume=True, force=True)
    with pytest.raises(FileExistsError, match=r"already holds files.*resume=True to continue"):
        rd.train_apex("navigation", 1, out=run, seed=4)
    # Another replay capacity: the learner's own CheckpointError, naming the file.
    with pytest.raises(RuntimeError, match=r"checkpoint.rlckpt: the checkpoint's replay capacity "
                                           r"is 1000000, this learner's 5000"):
        rd.train_apex("navigation", 1, out=run, seed=4, replay_capacity=5000, resume=True)
    # A state file of another checkpoint (an older one put back): refused, not mispaired.
    state = json.loads((run / "apex_state.json").read_text())
    older = dict(state["current"], generation=state["current"]["generation"] - 1)
    (run / "apex_state.json").write_text(json.dumps({**state, "current": older,
                                                     "previous": None}))
    with pytest.raises(ValueError, match=r"checkpoint.rlckpt' is of generation 1, .* holds "
                                         r"generations \[0\]: they are not of one checkpoint"):
        rd.train_apex("navigation", 1, out=run, seed=4, resume=True)
    (run / "apex_state.json").unlink()
    with pytest.raises(FileNotFoundError, match="holds checkpoint.rlckpt but no apex_state.json"):
        rd.train_apex("navigation", 1, out=run, seed=4, resume=True)


def kill_process(pid):
    os.kill(pid, signal.SIGKILL)


def test_a_collector_whose_process_or_node_dies_is_replaced_and_counted(ray_cluster, tmp_path):
    import rlnav.distributed as rd

    events, killed = [], []

    def on_progress(info):
        events.append(info)
        collectors = info["collectors"]
        if not killed and info["episode"] >= 2:  # collector 0's process
            killed.append(collectors[0]["pid"])
            kill_process(collectors[0]["pid"])
        elif len(killed) == 1 and collectors[0]["pid"] != killed[0]:  # collector 1's node
            node = next(n for n in ray_cluster.workers if n.node_id == collectors[1]["node"])
            killed.append(collectors[1]["pid"])
            ray_cluster.remove_worker(node)
            ray_cluster.add_worker()

    result = rd.train_apex("navigation", 2, out=tmp_path, seed=5, envs_per_collector=2,
                           steps_per_request=16, batch_size=64, eval_every=0, max_episodes=14,
                           on_progress=on_progress)
    assert len(killed) == 2
    assert (result.outcome, result.episodes) == ("episode_limit", 14)
    assert result.collector_restarts == result.restarts_this_call == 2
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["collector_restarts"] == 2
    restarts = summary["restarts"]
    assert [r["collector"] for r in restarts] == [0, 1]
    assert [r["seed"] for r in restarts] == [rd.apex.collector_seed(5, 0, 0, 1),
                                             rd.apex.collector_seed(5, 1, 0, 2)]
    assert "ActorDiedError" in restarts[0]["error"]
    # The replacements worked: both sent transitions after they started.
    for r in restarts:
        assert result.steps_per_collector[r["collector"]] > r["collector_steps"]
    last = events[-1]["collectors"]
    assert last[0]["pid"] != killed[0] and last[1]["pid"] != killed[1]
    assert events[-1]["collector_restarts"] == 2
    assert [int(r["episode"]) for r in read_log(tmp_path / "train_log.csv")] == list(range(1, 15))


def test_a_death_past_max_collector_restarts_is_a_cluster_error(ray_cluster, tmp_path):
    import rlnav.distributed as rd

    killed = []

    def on_progress(info):
        pid = info["collectors"][0]["pid"]
        if info["episode"] >= 2 and pid not in killed:  # the first collector 0, then its
            killed.append(pid)                           # replacement
            kill_process(pid)

    with pytest.raises(rd.ClusterError, match=r"(?s)collector 0 on scenario 'navigation' died "
                                              r"\(ActorDiedError: .*\); 1 collector restart made "
                                              r"in this call, max_collector_restarts=1$"):
        rd.train_apex("navigation", 2, out=tmp_path, seed=6, envs_per_collector=2,
                      steps_per_request=16, batch_size=64, eval_every=0, max_episodes=200,
                      max_collector_restarts=1, on_progress=on_progress)
    assert len(killed) == 2
    # What was learnt until then is kept: a checkpoint to resume from.
    state = json.loads((tmp_path / "apex_state.json").read_text())["current"]
    assert state["collector_restarts"] == 1 and state["episodes"] >= 2
    assert len(read_log(tmp_path / "train_log.csv")) == state["episodes"]
