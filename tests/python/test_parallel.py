"""rlnav.parallel: the formation env checked by PettingZoo's own tests and a multi-step seed test."""

import subprocess

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test

import rlnav


def test_pettingzoo_parallel_api_test_passes():
    parallel_api_test(rlnav.RlnavParallelEnv("triangle_near_slots"), num_cycles=200)


def test_pettingzoo_seed_test_passes():
    parallel_seed_test(lambda: rlnav.RlnavParallelEnv("triangle_near_slots"), num_cycles=50)


def rollout(seed, steps=250):
    env = rlnav.RlnavParallelEnv("triangle_near_slots")
    obs, _ = env.reset(seed=seed)
    trace = []
    for k in range(steps):
        if not env.agents:
            break
        actions = {a: np.array([0.5 * np.cos(0.1 * k + i), 0.4 * np.sin(0.07 * k)])
                   for i, a in enumerate(env.agents)}
        obs, rewards, terminated, truncated, infos = env.step(actions)
        trace.append((sorted(obs.items(), key=lambda kv: kv[0]),
                      sorted(rewards.items()), sorted(terminated.items())))
    return trace


def test_same_seed_gives_the_same_multi_step_episode_and_another_seed_does_not():
    a, b, c = rollout(8), rollout(8), rollout(9)
    assert len(a) == len(b) and len(a) > 10
    for (oa, ra, ta), (ob, rb, tb) in zip(a, b):
        assert ra == rb and ta == tb
        for (ka, va), (kb, vb) in zip(oa, ob):
            assert ka == kb and np.array_equal(va, vb)
    assert not np.array_equal(a[0][0][0][1], c[0][0][0][1])


def test_agents_spaces_and_infos():
    assert rlnav.FormationParallelEnv is rlnav.RlnavParallelEnv
    env = rlnav.RlnavParallelEnv("triangle_near_slots")
    assert env.possible_agents == ["follower_1", "follower_2"]
    assert env.observation_space("follower_1") is env.observation_space("follower_1")
    obs, infos = env.reset(seed=1)
    assert set(obs) == set(env.possible_agents)
    assert obs["follower_2"] in env.observation_space("follower_2")
    assert {"r_g", "d_goal", "reason", "formation_success"} <= set(infos["follower_1"])
    with pytest.raises(ValueError, match="missing"):
        env.step({"follower_1": np.zeros(2)})
    with pytest.raises(ValueError, match=r"expected shape \(2,\)"):
        env.step({"follower_1": np.zeros(3), "follower_2": np.zeros(2)})


def test_a_done_agent_leaves_agents_and_the_episode_ends_when_all_are_done():
    env = rlnav.RlnavParallelEnv("triangle_near_slots")
    env.reset(seed=2)
    seen_done = set()
    for _ in range(env.max_steps + 1):
        if not env.agents:
            break
        live = list(env.agents)
        _, _, terminated, truncated, _ = env.step({a: np.zeros(2) for a in live})
        assert set(terminated) == set(live)
        for a in live:
            if terminated[a] or truncated[a]:
                seen_done.add(a)
                assert a not in env.agents
    assert env.agents == [] and seen_done == set(env.possible_agents)
    with pytest.raises(RuntimeError, match="call reset"):
        env.step({})


def test_python_formation_episode_equals_rlnav_run_bit_for_bit(rlnav_cli, tmp_path):
    """The shipped follower policy on both followers, through PettingZoo and through `rlnav run`."""
    out = tmp_path / "run"
    subprocess.run([rlnav_cli, "run", "triangle_near_slots", "--policy", "follower_sac.policy",
                    "--episodes", "1", "--out", out, "--no-images"],
                   check=True, capture_output=True)
    cpp = rlnav.read_record(out / "episodes" / "ep000")
    policy = rlnav.load_policy("follower_sac.policy")
    env = rlnav.RlnavParallelEnv("triangle_near_slots", record=True)
    obs, _ = env.reset(seed=env.evaluation_seeds[0])
    while env.agents:
        obs, *_ = env.step({a: policy.act(obs[a]) for a in env.agents})
    py = env.episode_record()
    assert [r.role for r in py.robots] == ["leader", "follower", "follower"]
    assert (py.num_steps, py.reason, py.success) == (cpp.num_steps, cpp.reason, cpp.success)
    for robot in range(3):
        for field in ("x", "y", "theta", "v", "omega", "a_force", "a_torque", "x_rel", "y_rel"):
            a, b = getattr(cpp.robots[robot], field), getattr(py.robots[robot], field)
            assert np.array_equal(a, b, equal_nan=True), (robot, field)
    for robot in (1, 2):
        assert np.array_equal(cpp.robots[robot].terms, py.robots[robot].terms)


def test_a_single_agent_env_is_a_one_agent_parallel_env_with_the_same_episode():
    parallel = rlnav.RlnavParallelEnv("navigation")
    single = rlnav.RlnavEnv("navigation")
    assert parallel.possible_agents == ["robot"]
    obs, _ = parallel.reset(seed=4)
    obs_single, _ = single.reset(seed=4)
    assert np.array_equal(obs["robot"], obs_single)
    steps = 0
    while parallel.agents:
        a = np.array([0.7, 0.2 * np.cos(steps)])
        obs, rewards, terminated, truncated, _ = parallel.step({"robot": a})
        obs_single, reward, term_single, trunc_single, _ = single.step(a)
        assert np.array_equal(obs["robot"], obs_single) and rewards["robot"] == reward
        assert (terminated["robot"], truncated["robot"]) == (term_single, trunc_single)
        steps += 1
    assert term_single or trunc_single
    assert steps > 5


def test_formation_starts_from_given_poses():
    env = rlnav.RlnavParallelEnv("triangle_near_slots", record=True)
    poses = [[0.0, 0.0, 0.0], [-1.0, 0.75, 0.1], [-1.0, -0.75, -0.1]]
    env.reset(seed=1, options={"poses": poses})
    record = env.episode_record()
    for robot, pose in zip(record.robots, poses):
        assert [robot.x[0], robot.y[0], robot.theta[0]] == pytest.approx(pose, abs=1e-12)
    with pytest.raises(ValueError, match="pose"):
        env.reset(seed=1, options={"poses": poses[:2]})
