"""rlnav.distributed.evaluate on a local 2-node Ray cluster: the metrics.json and records of the
episodes gathered from the actors are byte for byte those of a local `rlnav eval` with the same
seeds, whichever node ran which episode; bad input is a clear error on the driver."""

import filecmp
import json
import os
import pathlib
import shutil
import socket
import subprocess
import sys
import tempfile
import textwrap
import threading
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
NAVIGATION = ROOT / "scenarios" / "navigation.yaml"


def local_eval(rlnav_cli, out, scenario, policy, *args):
    subprocess.run(
        [str(rlnav_cli), "eval", str(scenario), "--policy", policy, "--out", str(out),
         "--no-images", *args],
        check=True, capture_output=True, timeout=600,
    )
    return out


def assert_same_records(a: pathlib.Path, b: pathlib.Path, count: int) -> None:
    names = sorted(os.listdir(a))
    assert names == sorted(os.listdir(b))
    assert len(names) == count
    for name in names:
        match, mismatch, errors = filecmp.cmpfiles(
            a / name, b / name, ["episode.csv", "robots.csv", "obstacles.csv"], shallow=False
        )
        assert (mismatch, errors) == ([], []), name


def test_200_episodes_on_two_nodes_equal_a_local_rlnav_eval(ray_cluster, rlnav_cli, tmp_path):
    import rlnav.distributed as rd

    local = local_eval(rlnav_cli, tmp_path / "local", "navigation", "navigation_sac.policy",
                       "--episodes", "200")
    result = rd.evaluate("navigation", "navigation_sac.policy", episodes=200,
                         out=tmp_path / "ray")
    assert len(result.episodes_per_node) == 2, result.episodes_per_node  # both nodes worked
    assert sum(result.episodes_per_node.values()) == 200
    assert (tmp_path / "ray" / "metrics.json").read_bytes() == (local / "metrics.json").read_bytes()
    assert result.metrics_json.encode() == (local / "metrics.json").read_bytes()
    assert_same_records(tmp_path / "ray" / "episodes", local / "episodes", 200)
    assert result.metrics["episodes"] == 200
    # The shipped SAC agent is good but not perfect from random starts: a metric that can differ.
    assert 0.5 < result.metrics["success_rate"] <= 1.0


def test_a_node_that_dies_mid_evaluation_changes_nothing(ray_cluster, rlnav_cli, tmp_path):
    """Its actor is restarted on a fresh node and reruns its episodes: the same bytes."""
    import rlnav.distributed as rd

    killed = []
    scratch = pathlib.Path(tempfile.gettempdir())
    before = set(scratch.glob("rlnav-eval-worker-*"))

    def on_progress(done, total):
        if not killed and done >= 60:
            node = ray_cluster.workers[0]
            killed.append((node.node_id, done))
            ray_cluster.remove_worker(node)
            ray_cluster.add_worker()

    local = local_eval(rlnav_cli, tmp_path / "local", "navigation", "navigation_sac.policy",
                       "--episodes", "300")
    result = rd.evaluate("navigation", "navigation_sac.policy", episodes=300,
                         episodes_per_task=10, on_progress=on_progress)
    assert killed and killed[0][1] < 300
    # 2 nodes first, then the new one where Ray restarts the killed actor; on a loaded machine
    # Ray may give the restart up (RayActorError) and the other actor takes its episodes instead,
    # so 2 nodes. Either way the bytes are the local run's.
    assert len(result.episodes_per_node) in (2, 3), result.episodes_per_node
    assert killed[0][0] in result.episodes_per_node
    assert result.metrics_json.encode() == (local / "metrics.json").read_bytes()
    # The killed actor's scratch directory stays behind, as on a dead machine's disk: remove it.
    for left in set(scratch.glob("rlnav-eval-worker-*")) - before:
        shutil.rmtree(left, ignore_errors=True)


def test_the_same_episodes_from_one_actor_or_many_and_any_task_size(ray_cluster):
    import rlnav.distributed as rd

    scratch = pathlib.Path(tempfile.gettempdir())
    before = set(scratch.glob("rlnav-eval*"))
    one = rd.evaluate("navigation", "navigation_sac.policy", episodes=12, workers=1,
                      episodes_per_task=12)
    many = rd.evaluate("navigation", "navigation_sac.policy", episodes=12, workers=2,
                       episodes_per_task=1)
    assert len(one.episodes_per_node) == 1
    assert len(many.episodes_per_node) == 2
    assert one.metrics_json == many.metrics_json
    assert [r.seed for r in one.records] == [r.seed for r in many.records] == list(
        range(5100, 5112))
    # Neither the actors (killed without destructors) nor the driver left files behind.
    assert set(scratch.glob("rlnav-eval*")) == before


def test_the_scenario_protocol_with_its_fixed_starts(ray_cluster, rlnav_cli, tmp_path):
    import rlnav.distributed as rd

    local = local_eval(rlnav_cli, tmp_path / "local", "navigation", "navigation_sac.policy")
    result = rd.evaluate("navigation", "navigation_sac.policy", out=tmp_path / "ray")
    assert result.metrics_json.encode() == (local / "metrics.json").read_bytes()
    assert_same_records(tmp_path / "ray" / "episodes", local / "episodes", 10)
    assert [start for _, start in result.episodes][0] is not None


def test_explicit_seeds_equal_rlnav_eval_of_a_scenario_with_those_seeds(
        ray_cluster, rlnav_cli, tmp_path):
    import rlnav.distributed as rd

    seeds = [11, 3, 99, 3, 123456789]
    scenario = tmp_path / "nav_seeds.yaml"
    scenario.write_text(
        f"base: {NAVIGATION}\nevaluation:\n  episodes: {len(seeds)}\n  seeds: {seeds}\n"
        "  starts: []\n"
    )
    local = local_eval(rlnav_cli, tmp_path / "local", scenario, "navigation_sac.policy",
                       "--episodes", str(len(seeds)))
    result = rd.evaluate("navigation", "navigation_sac.policy", seeds=seeds)
    assert result.metrics_json.encode() == (local / "metrics.json").read_bytes()
    assert [r.seed for r in result.records] == seeds
    # An int is the first seed: seeds 5100.. are the scenario's own.
    first = rd.evaluate("navigation", "navigation_sac.policy", episodes=3, seeds=5100)
    scenario_seeds = rd.evaluate("navigation", "navigation_sac.policy", episodes=3)
    assert first.metrics_json == scenario_seeds.metrics_json
    other = rd.evaluate("navigation", "navigation_sac.policy", episodes=3, seeds=7)
    assert other.metrics_json != first.metrics_json


def test_leader_with_obstacles_and_the_lstm_encoder(ray_cluster, rlnav_cli, tmp_path):
    import rlnav.distributed as rd

    local = local_eval(rlnav_cli, tmp_path / "local", "leader_deploy", "leader_sac.policy",
                       "--episodes", "6")
    result = rd.evaluate("leader_deploy", "leader_sac.policy", episodes=6, out=tmp_path / "ray",
                         episodes_per_task=1)
    assert result.metrics_json.encode() == (local / "metrics.json").read_bytes()
    assert_same_records(tmp_path / "ray" / "episodes", local / "episodes", 6)
    assert result.records[0].num_obstacles > 0


def test_a_scenario_or_policy_that_fails_to_load(ray_cluster, tmp_path):
    import rlnav.distributed as rd

    # The plan is made on the driver by the library: a bad scenario fails there, at its line.
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"base: {NAVIGATION}\nconfig:\n  max_stepz: 10\n")
    with pytest.raises(ValueError, match=r"bad\.yaml:3:3: config\.max_stepz: unknown key"):
        rd.evaluate(bad, "navigation_sac.policy", episodes=2)
    with pytest.raises(ValueError, match=r"missing\.yaml"):
        rd.evaluate(tmp_path / "missing.yaml", "navigation_sac.policy", episodes=2)
    # A policy for another observation is built, and refused, on the worker, which says so.
    with pytest.raises(rd.WorkerError, match=r"failed to load on a worker: ValueError: policy: "
                                             r"'leader_sac.policy' takes a 22-value observation, "
                                             r"the env gives 6 \[worker \d+ on 127\.0\.0\.1, "
                                             r"node [0-9a-f]{8}\]$"):
        rd.evaluate("navigation", "leader_sac.policy", episodes=2)
    with pytest.raises(rd.WorkerError, match="shield: scenario 'navigation' has no "
                                             "follower_shield"):
        rd.evaluate("navigation", "go-to-goal", episodes=1, shield=True)


def test_bad_arguments_are_refused_on_the_driver(ray_cluster, tmp_path):
    import rlnav.distributed as rd

    with pytest.raises(ValueError, match="policy: 'no_such.policy' is neither one of go-to-goal"):
        rd.evaluate("navigation", "no_such.policy", episodes=2)
    with pytest.raises(ValueError, match="episodes: 3 given with 2 seeds"):
        rd.evaluate("navigation", "navigation_sac.policy", episodes=3, seeds=[1, 2])
    with pytest.raises(ValueError, match="expected 1 to 10000"):
        rd.evaluate("navigation", "navigation_sac.policy", episodes=0)
    # Checked before a list of 10^9 seeds is made (it was made first).
    with pytest.raises(ValueError, match="episodes: expected 1 to 10000, got 1000000000"):
        rd.evaluate("navigation", "navigation_sac.policy", episodes=10**9)
    with pytest.raises(TypeError, match="seeds: expected an int or a sequence of ints, got '123'"):
        rd.evaluate("navigation", "navigation_sac.policy", seeds="123")
    with pytest.raises(TypeError, match="seeds: expected ints, got 1.7"):
        rd.evaluate("navigation", "navigation_sac.policy", seeds=[1.7])
    with pytest.raises(TypeError, match="episodes: expected an int, got 2.5"):
        rd.evaluate("navigation", "navigation_sac.policy", episodes=2.5)
    with pytest.raises(ValueError, match="episodes_per_task: expected >= 1, got 0"):
        rd.evaluate("navigation", "navigation_sac.policy", episodes=2, episodes_per_task=0)
    with pytest.raises(TypeError, match="pickled"):
        rd.evaluate("navigation", object(), episodes=2)
    with pytest.raises(ValueError, match="out: expected a directory, got an empty path"):
        rd.evaluate("navigation", "navigation_sac.policy", episodes=1, out="", force=True)
    rd.evaluate("navigation", "navigation_sac.policy", episodes=1, out=tmp_path)
    with pytest.raises(FileExistsError, match="force=True"):
        rd.evaluate("navigation", "navigation_sac.policy", episodes=1, out=tmp_path)


def test_force_replaces_an_evaluation_of_the_earlier_records_layout(ray_cluster, tmp_path):
    """Before issue 28 an evaluation wrote records/epNNN; force=True replaces that layout too, and
    keeps a file that is not an evaluation's."""
    import rlnav.distributed as rd

    old = tmp_path / "old"
    (old / "records" / "ep000").mkdir(parents=True)
    (old / "records" / "ep000" / "episode.csv").write_text("stale")
    (old / "metrics.json").write_text("{}")
    (old / "notes.txt").write_text("mine")
    with pytest.raises(FileExistsError, match="force=True"):
        rd.evaluate("navigation", "go-to-goal", episodes=2, out=old)
    rd.evaluate("navigation", "go-to-goal", episodes=2, out=old, force=True)
    assert sorted(p.name for p in old.iterdir()) == ["episodes", "metrics.json", "notes.txt"]
    assert sorted(p.name for p in (old / "episodes").iterdir()) == ["ep000", "ep001"]
    assert json.loads((old / "metrics.json").read_text())["episodes"] == 2


# Every built-in single-agent scenario with its default policy and its env's controller: the
# three doors run the episodes through the same run layer, so their metrics.json are the same
# bytes (before, the distributed actors dropped the follower shield and refused controllers).
DOOR_CASES = [
    ("navigation", "go-to-goal"), ("corridor_boxes", "apf"), ("dense_moving", "apf"),
    ("leader_deploy", "apf"), ("leader_train", "apf"), ("follower_deploy", "follow"),
    ("follower_train", "follow"),
]


@pytest.mark.parametrize("scenario,controller", DOOR_CASES)
def test_every_door_gives_the_same_metrics(ray_cluster, rlnav_cli, tmp_path, scenario,
                                           controller):
    import rlnav
    import rlnav.distributed as rd
    from rlnav import _rlnav

    assert sorted(s for s, _ in DOOR_CASES) == sorted(
        n for n in rlnav.scenario_names() if not n.startswith("triangle_"))
    for policy in ("default", controller):
        local = local_eval(rlnav_cli, tmp_path / f"local-{policy}", scenario, policy,
                           "--episodes", "3")
        expected = (local / "metrics.json").read_bytes()
        python = _rlnav.metrics_json(rlnav.run_episodes(scenario, policy, episodes=3))
        assert python.encode() == expected, (scenario, policy)
        ray = rd.evaluate(scenario, policy, episodes=3, workers=2, episodes_per_task=1)
        assert ray.metrics_json.encode() == expected, (scenario, policy)
        # (as JSON: a NaN metric, e.g. a navigation run's tracking error, is unequal to itself)
        assert json.dumps(rlnav.evaluate(scenario, policy, episodes=3)) == json.dumps(ray.metrics)


def test_the_shield_is_the_scenarios_in_every_door(ray_cluster, rlnav_cli, tmp_path):
    import rlnav
    import rlnav.distributed as rd

    for shield, args in ((None, ()), (False, ("--no-shield",))):
        local = local_eval(rlnav_cli, tmp_path / f"local-{shield}", "follower_deploy",
                           "follower_sac.policy", "--episodes", "4", *args)
        ray = rd.evaluate("follower_deploy", "follower_sac.policy", episodes=4, shield=shield)
        assert ray.metrics_json.encode() == (local / "metrics.json").read_bytes(), shield
        assert json.dumps(rlnav.evaluate("follower_deploy", "follower_sac.policy", episodes=4,
                                         shield=shield)) == json.dumps(ray.metrics)


def test_more_actors_than_free_cpus_times_out_with_a_clear_error(ray_cluster):
    import ray

    import rlnav.distributed as rd

    # The third actor can never start; the two others must within the timeout, which is long
    # enough for them on a loaded machine too (3 s was not, once: 2 of 3 were reported).
    with pytest.raises(rd.ClusterError, match=r"1 of 3 evaluation actors .* did not start "
                                              r"within 8 s; the cluster has 2 CPUs"):
        rd.evaluate("navigation", "navigation_sac.policy", episodes=6, workers=3,
                    startup_timeout=8)
    # The actors were killed: the whole cluster is free again (Ray frees them asynchronously).
    deadline = time.monotonic() + 20
    while ray.available_resources().get("CPU", 0) != 2 and time.monotonic() < deadline:
        time.sleep(0.2)
    assert ray.available_resources().get("CPU", 0) == 2


def run_driver(code: str, timeout: float = 60) -> subprocess.CompletedProcess:
    """A fresh driver process (connect() keeps the first connection of a process)."""
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                          text=True, timeout=timeout)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_an_unreachable_cluster_address_is_a_clear_error_at_once():
    port = free_port()
    done = run_driver(f"""
        import time, rlnav.distributed as rd
        t = time.monotonic()
        try:
            rd.evaluate("navigation", "navigation_sac.policy", episodes=2,
                        address="127.0.0.1:{port}")
        except rd.ClusterError as e:
            print("ClusterError", e, round(time.monotonic() - t, 1))
    """)
    assert done.returncode == 0, done.stderr
    assert f"no Ray cluster at '127.0.0.1:{port}': Connection refused" in done.stdout
    assert float(done.stdout.split()[-1]) < 10


def test_an_address_that_is_not_a_ray_cluster_times_out():
    """A port that accepts connections and never answers: the driver gives up after its
    timeout instead of waiting for Ray's handshake forever."""
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(8)
    port = listener.getsockname()[1]
    listener.settimeout(0.2)
    accepted = []
    stop = threading.Event()

    def accept() -> None:
        while not stop.is_set():
            try:
                accepted.append(listener.accept()[0])
            except TimeoutError:
                pass

    thread = threading.Thread(target=accept, daemon=True)
    thread.start()
    try:
        done = run_driver(f"""
            import rlnav.distributed as rd
            try:
                rd.connect("127.0.0.1:{port}", timeout=5)
            except rd.ClusterError as e:
                print("ClusterError", e)
        """)
    finally:
        stop.set()
        thread.join(5)
        listener.close()
        for connection in accepted:
            connection.close()
    assert accepted, "the driver never connected"
    assert done.returncode == 0, done.stderr
    assert "ClusterError" in done.stdout, done.stdout + done.stderr
    assert "did not answer within 5 s" in done.stdout or "could not connect" in done.stdout


def test_the_command_line_on_an_existing_cluster_by_its_address(ray_cluster, rlnav_cli, tmp_path):
    """What docs/distributed.md tells a user on a real cluster: another driver process joins the
    running cluster by its address."""
    local = local_eval(rlnav_cli, tmp_path / "local", "navigation", "navigation_sac.policy",
                       "--episodes", "8")
    done = subprocess.run(
        [sys.executable, "-m", "rlnav.distributed", "evaluate", "navigation", "--policy",
         "navigation_sac.policy", "--episodes", "8", "--address", ray_cluster.address, "--out",
         str(tmp_path / "ray")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.encode() == (local / "metrics.json").read_bytes()
    assert (tmp_path / "ray" / "metrics.json").read_bytes() == (local / "metrics.json").read_bytes()
    assert "8 episodes in" in done.stderr and "on 2 nodes" in done.stderr
    bad = subprocess.run(
        [sys.executable, "-m", "rlnav.distributed", "evaluate", "navigation", "--policy",
         "no_such.policy", "--episodes", "2", "--address", ray_cluster.address],
        capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2
    assert "rlnav.distributed: error: policy: 'no_such.policy' is neither one of go-to-goal, apf, " \
        "dwa, follow, random nor a policy file (" in bad.stderr


def test_ctrl_c_keeps_the_episodes_that_completed_and_leaves_nothing_behind(ray_cluster,
                                                                           rlnav_cli, tmp_path):
    """Issue 29: Ctrl-C after 2,900 of 3,000 episodes kept nothing and left .tmp files in
    /tmp/rlnav-eval-worker-*. Now the completed episodes are written as rlnav eval writes them,
    and the actors write nothing to disk."""
    import rlnav
    import rlnav.distributed as rd

    def on_progress(done, total):
        if done >= 12:
            raise KeyboardInterrupt  # as Ctrl-C does on the driver's main thread

    before = set(pathlib.Path(tempfile.gettempdir()).glob("rlnav-eval-worker-*"))
    with pytest.raises(rd.Interrupted, match=r"interrupted after \d+ of 3000 episodes; their "
                                             r"records and metrics.json are in ") as caught:
        rd.evaluate("navigation", "go-to-goal", episodes=3000, out=tmp_path / "ray",
                    episodes_per_task=2, on_progress=on_progress)
    evaluation = caught.value.evaluation
    done = len(evaluation.records)
    assert 12 <= done < 3000
    names = sorted(p.name for p in (tmp_path / "ray" / "episodes").iterdir())
    assert names == sorted(f"ep{i:03d}" for i in range(3000)
                           if any(r.seed == 5100 + i for r in evaluation.records))
    assert (tmp_path / "ray" / "metrics.json").read_text() == evaluation.metrics_json
    assert json.loads(evaluation.metrics_json)["episodes"] == done
    # Each record is the one rlnav eval runs for its index.
    first = names[0]
    assert evaluation.records[0].seed == 5100 + int(first[2:])
    assert set(pathlib.Path(tempfile.gettempdir()).glob("rlnav-eval-worker-*")) <= before
    assert not list((tmp_path / "ray" / "episodes").glob(".*.tmp"))


def test_ctrl_c_before_any_episode_completed_writes_nothing(ray_cluster, tmp_path):
    import ray

    import rlnav.distributed as rd

    rd.evaluate("navigation", "go-to-goal", episodes=2, out=tmp_path / "ray")
    earlier = (tmp_path / "ray" / "metrics.json").read_bytes()
    # Ctrl-C while the driver waits for the first episode: the first ray.wait (the actors'
    # start) goes through, the next one is interrupted.
    original, calls = ray.wait, []

    def interrupted_wait(*args, **kwargs):
        calls.append(1)
        if len(calls) == 1:
            return original(*args, **kwargs)
        raise KeyboardInterrupt

    ray.wait = interrupted_wait
    try:
        with pytest.raises(rd.Interrupted, match=r"interrupted before the first of 50 episodes "
                                                 r"completed; nothing written"):
            rd.evaluate("navigation", "go-to-goal", episodes=50, out=tmp_path / "ray",
                        force=True)
    finally:
        ray.wait = original
    # The earlier evaluation is left as it was (its records and metrics.json).
    assert (tmp_path / "ray" / "metrics.json").read_bytes() == earlier
    assert sorted(p.name for p in (tmp_path / "ray" / "episodes").iterdir()) == ["ep000", "ep001"]
