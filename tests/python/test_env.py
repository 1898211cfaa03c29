"""rlnav.env: the Gymnasium envs, checked by Gymnasium's own env checker and against C++."""

import pickle
import subprocess
import sys
import textwrap

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rlnav

REGISTERED = sorted(rlnav.REGISTERED)


@pytest.mark.parametrize("env_id", REGISTERED)
def test_gymnasium_env_checker_passes_with_warnings_as_errors(env_id):
    env = gymnasium.make(env_id)
    check_env(env.unwrapped)  # pytest turns every warning into an error (pyproject.toml)
    env.close()


def test_env_checker_passes_in_rgb_array_mode():
    env = gymnasium.make("rlnav/Navigation-v0", render_mode="rgb_array", render_size=(480, 360))
    check_env(env.unwrapped)


@pytest.mark.parametrize(
    "env_id, obs_dim",
    [("rlnav/Navigation-v0", 6), ("rlnav/Leader-v0", 22), ("rlnav/Follower-v0", 26)],
)
def test_spaces_are_float64_boxes_with_the_envs_sizes(env_id, obs_dim):
    env = gymnasium.make(env_id)
    assert env.action_space == gymnasium.spaces.Box(-1.0, 1.0, (2,), np.float64)
    assert env.observation_space.dtype == np.float64
    if obs_dim is not None:
        assert env.observation_space.shape == (obs_dim,)
    obs, info = env.reset(seed=3)
    assert obs.dtype == np.float64 and obs.shape == env.observation_space.shape


def test_make_takes_any_scenario_file_and_names_bad_keys_with_file_and_line(tmp_path):
    env = rlnav.make("leader_deploy")
    assert env.unwrapped.core.name == "leader"
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nenv: navigation\nconfig:\n  max_stepz: 3\n")
    with pytest.raises(ValueError, match=r"bad\.yaml:4:3: config\.max_stepz: unknown key"):
        rlnav.make(str(bad))
    with pytest.raises(ValueError, match="built-in"):
        rlnav.make("no_such_scenario")


def test_same_seed_same_episode_different_seed_different():
    def rollout(seed):
        env = gymnasium.make("rlnav/Navigation-v0")
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for k in range(40):
            obs, _, terminated, truncated, _ = env.step(np.array([0.6, 0.3 * np.sin(k)]))
            out.append(obs)
            if terminated or truncated:
                break
        return np.array(out)

    a, b, c = rollout(11), rollout(11), rollout(12)
    assert np.array_equal(a, b)
    assert not np.array_equal(a[0], c[0])


def test_first_unseeded_reset_is_drawn_from_np_random_and_later_ones_continue():
    env = rlnav.RlnavEnv("navigation")
    env.np_random = np.random.default_rng(5)  # what reset() draws the C++ seed from
    obs1, _ = env.reset()
    twin = rlnav.RlnavEnv("navigation")
    obs_seeded, _ = twin.reset(seed=int(np.random.default_rng(5).integers(0, 2**63)))
    assert np.array_equal(obs1, obs_seeded)
    obs2, _ = env.reset()
    obs2_twin, _ = twin.reset()
    assert np.array_equal(obs2, obs2_twin)
    assert not np.array_equal(obs1, obs2)


def test_step_returns_python_types_and_every_reward_term_by_name():
    env = gymnasium.make("rlnav/Navigation-v0")
    _, info = env.reset(seed=1)
    assert set(info) == {"r_s", "r_c", "r_p", "r_d", "r_v", "r_w", "d_min", "d_goal", "reason",
                         "time", "step"}
    assert info["reason"] == "none" and info["step"] == 0 and info["time"] == 0.0
    obs, reward, terminated, truncated, info = env.step(np.array([1.0, 0.0]))
    assert type(reward) is float and type(terminated) is bool and type(truncated) is bool
    terms = [info[k] for k in ("r_s", "r_c", "r_p", "r_d", "r_v", "r_w")]
    assert reward == pytest.approx(sum(terms), abs=1e-12)
    assert info["step"] == 1 and info["time"] == pytest.approx(0.1)
    assert info["d_goal"] == pytest.approx(np.hypot(obs[0], obs[1]))
    assert info["d_min"] == np.inf  # navigation has no obstacles


def test_episode_ends_by_time_limit_after_max_steps():
    env = rlnav.RlnavEnv("navigation")
    env.reset(seed=2)
    steps = 0
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(2))
        steps += 1
        if terminated or truncated:
            break
    assert (terminated, truncated, info["reason"], steps) == (False, True, "time_limit", 300)
    with pytest.raises(RuntimeError, match="finished episode"):
        env.step(np.zeros(2))


def test_bad_actions_raise_value_errors_with_the_cpp_message():
    env = rlnav.RlnavEnv("navigation")
    env.reset(seed=1)
    with pytest.raises(ValueError, match=r"navigation: action: expected 2 values \[a_F, a_T\], got 3"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match=r"expected a 1-d array of 2 values, got shape \(1, 2\)"):
        env.step(np.zeros((1, 2)))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([0.0, np.inf]))
    obs, *_ = env.step([0.5, 0.5])  # a list is converted
    assert obs.shape == (6,)


def test_observation_arrays_are_fresh_and_never_change_under_the_user():
    env = rlnav.RlnavEnv("navigation")
    obs0, _ = env.reset(seed=4)
    kept = obs0.copy()
    obs1, *_ = env.step(np.array([1.0, 0.5]))
    env.step(np.array([1.0, 0.5]))
    assert np.array_equal(obs0, kept)
    assert not np.shares_memory(obs0, obs1)
    obs1[:] = 7.0  # writing into a returned array changes nothing in the env
    obs2, *_ = env.step(np.array([0.0, 0.0]))
    assert not np.any(obs2 == 7.0)


def test_reset_options_start_the_episode_from_a_pose():
    env = rlnav.RlnavEnv("navigation")
    obs, _ = env.reset(seed=1, options={"start": [1.0, -0.5, 0.25]})
    assert obs[0] == 1.0 and obs[1] == -0.5
    assert obs[4] == pytest.approx(np.cos(0.25)) and obs[5] == pytest.approx(np.sin(0.25))
    with pytest.raises(ValueError, match="unknown keys"):
        env.reset(options={"begin": [0, 0, 0]})


def test_follower_env_starts_from_one_pose_per_robot_and_refuses_a_single_start():
    env = rlnav.RlnavEnv("follower_train", record=True)
    assert [r["role"] for r in env.core.robots] == ["leader", "follower"]
    env.reset(seed=1, options={"poses": [[1.0, 2.0, 0.5], [0.2, 2.1, 0.4]]})
    record = env.episode_record()
    assert (record.robots[0].x[0], record.robots[0].y[0]) == (1.0, 2.0)
    assert (record.robots[1].x[0], record.robots[1].y[0]) == (0.2, 2.1)
    with pytest.raises(ValueError, match="has 2 robots"):
        env.reset(options={"start": [0.0, 0.0, 0.0]})


def test_a_multi_agent_scenario_is_refused_by_the_gymnasium_env():
    with pytest.raises(ValueError, match="formation.*2 agents.*RlnavParallelEnv"):
        rlnav.RlnavEnv("triangle_near_slots")


def test_rgb_array_render_draws_the_episode_so_far():
    env = rlnav.RlnavEnv("leader_train", render_mode="rgb_array", render_size=(480, 360))
    env.reset(seed=7)
    first = env.render()
    assert first.shape == (360, 480, 3) and first.dtype == np.uint8
    for _ in range(30):
        env.step(np.array([1.0, 0.4]))
    later = env.render()
    assert later.shape == (360, 480, 3)
    assert np.count_nonzero(np.any(later != first, axis=2)) > 100  # the trajectory was drawn
    assert len(np.unique(later.reshape(-1, 3), axis=0)) > 10  # obstacles, robot, axes: colours
    record = env.episode_record()
    assert record.num_steps == 31 and record.robots[0].role == "leader"


def test_envs_cannot_be_pickled_but_their_factories_can():
    env = rlnav.RlnavEnv("navigation")
    with pytest.raises(TypeError, match="cannot be pickled.*EnvFactory"):
        pickle.dumps(env)
    factory = pickle.loads(pickle.dumps(rlnav.EnvFactory("navigation", record=True)))
    made = factory()
    assert isinstance(made, rlnav.RlnavEnv) and made.core.recording


def test_async_vector_env_over_factories_matches_sync():
    factories = [rlnav.EnvFactory("navigation")] * 2
    actions = np.tile(np.array([[0.8, -0.3]]), (2, 1))
    async_env = gymnasium.vector.AsyncVectorEnv(factories)
    try:
        a_obs, _ = async_env.reset(seed=21)
        a_next, *_ = async_env.step(actions)
    finally:
        async_env.close()
    sync_env = gymnasium.vector.SyncVectorEnv(factories)
    s_obs, _ = sync_env.reset(seed=21)
    s_next, *_ = sync_env.step(actions)
    assert np.array_equal(a_obs, s_obs) and np.array_equal(a_next, s_next)


def test_python_episodes_equal_rlnav_eval_bit_for_bit(rlnav_cli, tmp_path):
    """The same seeds and starts through Python and through `rlnav eval` give the same records."""
    out = tmp_path / "eval"
    subprocess.run(
        [rlnav_cli, "eval", "navigation", "--policy", "navigation_sac.policy", "--episodes", "3",
         "--out", out, "--no-images"],
        check=True, capture_output=True)
    policy = rlnav.load_policy("navigation_sac.policy")
    env = rlnav.RlnavEnv("navigation", record=True)
    seeds = env.core.evaluation_seeds
    for i in range(3):
        cpp = rlnav.read_record(out / "episodes" / f"ep{i:03d}")
        obs, _ = env.reset(seed=seeds[i])
        while True:
            obs, _, terminated, truncated, _ = env.step(policy.act(obs))
            if terminated or truncated:
                break
        py = env.episode_record()
        assert cpp.num_steps == py.num_steps and cpp.reason == py.reason
        for field in ("x", "y", "theta", "v", "omega", "a_force", "a_torque", "reward"):
            assert np.array_equal(getattr(cpp.robots[0], field), getattr(py.robots[0], field)), field
        assert np.array_equal(cpp.robots[0].terms, py.robots[0].terms)


def test_one_env_stepped_from_two_threads_is_a_clear_error_not_a_crash():
    """Issue 29: two Python threads stepping one env crashed the interpreter (exit 139); the
    second thread now gets a RuntimeError while the first goes on."""
    code = textwrap.dedent("""
        import threading, time, numpy as np, rlnav
        env = rlnav.RlnavEnv("navigation")
        env.reset(seed=1)
        errors, steps = [], [0]
        def drive():
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline and not errors:
                try:
                    _, _, term, trunc, _ = env.step(np.array([0.3, 0.1]))
                    steps[0] += 1
                    if term or trunc:
                        env.reset()
                except RuntimeError as e:
                    errors.append(str(e))
        threads = [threading.Thread(target=drive) for _ in range(2)]
        for t in threads: t.start()
        for t in threads: t.join()
        print(steps[0] > 0, errors[0] if errors else "no error")
    """)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("True Env."), done.stdout
    assert "called while another thread is using this object; it is not thread-safe" \
        in done.stdout


def test_reset_checks_the_seed_then_the_start_as_the_command_line_does():
    env = rlnav.RlnavEnv("navigation")
    with pytest.raises(ValueError, match=r"start\[0\] \(robot\): expected a finite pose inside "
                                         r"the workspace \(\|x\| < 2.5, \|y\| < 2.5\), got "
                                         r"\[10, 0, 0\]"):
        env.reset(seed=1, options={"start": [10, 0, 0]})
    leader = rlnav.RlnavEnv("leader_deploy")
    with pytest.raises(ValueError, match=r"start\[0\] \(leader\): expected a start clear of the "
                                         r"obstacles, got \[-4, 2, 0\], which overlaps "
                                         r"obstacles\[0\]"):
        leader.reset(seed=1, options={"start": [-4.0, 2.0, 0.0]})
    # A seed out of range is refused before the start is taken: nothing is left pending.
    with pytest.raises(ValueError, match=r"seed: expected an int in \[0, 2\^64\), got "
                                         r"1180591620717411303424"):
        env.reset(seed=2**70, options={"start": [1.0, 0.0, 0.0]})
    obs, _ = env.reset(seed=3)
    drawn, _ = rlnav.RlnavEnv("navigation").reset(seed=3)
    np.testing.assert_array_equal(obs, drawn)  # the refused start was not used
    with pytest.raises(ValueError, match=r"seed: expected an int in \[0, 2\^64\), got "
                                         r"18446744073709551616"):
        env.reset(seed=2**64)
    obs, _ = env.reset(seed=2**64 - 1)  # the largest seed is fine
    assert np.isfinite(obs).all()
