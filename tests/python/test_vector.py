"""rlnav.vector: the native vector env against Gymnasium's SyncVectorEnv and its semantics."""

import weakref

import gymnasium
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import rlnav


def actions_for(step, num_envs):
    k = np.arange(num_envs)
    return np.stack([np.cos(0.1 * step + k), np.sin(0.05 * step * (k + 1))], axis=1)


def assert_infos_equal(native, sync):
    assert set(native) == set(sync)
    for key, value in sync.items():
        if isinstance(value, dict):  # SAME_STEP's final_info
            assert_infos_equal(native[key], value)
            continue
        assert native[key].dtype == value.dtype, key
        if key == "final_obs":  # an object array: an observation or None per env
            for a, b in zip(native[key], value):
                assert (a is None) == (b is None), key
                if a is not None:
                    assert a.dtype == b.dtype and np.array_equal(a, b), key
            continue
        assert np.array_equal(native[key], value), key


@pytest.mark.parametrize(
    "scenario,mode",
    [
        ("navigation", AutoresetMode.NEXT_STEP),
        ("leader_train", AutoresetMode.NEXT_STEP),
        ("navigation", AutoresetMode.SAME_STEP),
        ("leader_train", AutoresetMode.SAME_STEP),
    ],
)
def test_trajectories_equal_sync_vector_env_over_the_single_env(scenario, mode):
    n = 3
    native = rlnav.RlnavVectorEnv(scenario, num_envs=n, num_threads=2, autoreset_mode=mode)
    sync = SyncVectorEnv([rlnav.EnvFactory(scenario)] * n, autoreset_mode=mode)
    assert sync.metadata["autoreset_mode"] == native.metadata["autoreset_mode"]
    o1, i1 = native.reset(seed=40)
    o2, i2 = sync.reset(seed=40)
    assert np.array_equal(o1, o2)
    assert_infos_equal(i1, i2)
    ended = 0
    for step in range(320):  # past the 300-step limit: every env autoresets at least once
        a = actions_for(step, n)
        r1 = native.step(a)
        r2 = sync.step(a)
        for x, y in zip(r1[:4], r2[:4]):
            assert x.dtype == y.dtype and np.array_equal(x, y), step
        assert_infos_equal(r1[4], r2[4])
        ended += int(np.sum(r1[2] | r1[3]))
    assert ended >= n


def test_make_vec_reaches_the_native_env_through_the_vector_entry_point():
    env = gymnasium.make_vec("rlnav/Navigation-v0", num_envs=4,
                             vectorization_mode="vector_entry_point")
    assert isinstance(env.unwrapped, rlnav.RlnavVectorEnv)
    obs, info = env.reset(seed=0)
    assert obs.shape == (4, 6) and obs.dtype == np.float64
    assert env.observation_space.shape == (4, 6) and env.action_space.shape == (4, 2)
    assert env.single_action_space == gymnasium.spaces.Box(-1.0, 1.0, (2,), np.float64)


def test_next_step_autoreset_reports_the_end_then_the_reset_with_reward_zero():
    env = rlnav.RlnavVectorEnv("navigation", num_envs=2, num_threads=1)
    env.reset(seed=3)
    drive_out = np.array([[1.0, 0.0], [0.0, 0.0]])  # env 0 drives straight until it leaves
    for _ in range(300):
        obs, rewards, terminated, truncated, info = env.step(drive_out)
        if terminated[0]:
            break
    assert terminated[0] and info["reason"][0] == "boundary" and rewards[0] < -50
    end_step = info["step"][0]
    single = rlnav.RlnavEnv("navigation")
    single.reset(seed=3)
    for _ in range(end_step):
        single.step(np.array([1.0, 0.0]))
    expected_reset, _ = single.reset()  # the env's RNG continues: the autoreset's start
    obs, rewards, terminated, truncated, info = env.step(np.array([[np.nan, np.nan], [0.0, 0.0]]))
    assert env.autoreset[0] and not env.autoreset[1]
    assert rewards[0] == 0.0 and not terminated[0] and not truncated[0]
    assert info["step"][0] == 0 and info["reason"][0] == "none"
    assert np.array_equal(obs[0], expected_reset)  # its (NaN) action was ignored


def test_reset_with_a_list_of_seeds_seeds_each_env():
    env = rlnav.RlnavVectorEnv("navigation", num_envs=3)
    obs, _ = env.reset(seed=[5, None, 7])
    single = rlnav.RlnavEnv("navigation")
    assert np.array_equal(obs[0], single.reset(seed=5)[0])
    assert np.array_equal(obs[2], single.reset(seed=7)[0])
    obs_int, _ = env.reset(seed=5)
    assert np.array_equal(obs_int[0], obs[0])
    assert np.array_equal(obs_int[2], single.reset(seed=7)[0])  # seed 5 + 2
    with pytest.raises(ValueError, match="expected 3 seeds"):
        env.reset(seed=[1, 2])


def test_info_masks_mark_every_key_of_every_env():
    env = rlnav.RlnavVectorEnv("navigation", num_envs=4)
    _, info = env.reset(seed=1)
    for key in ("r_s", "r_p", "d_min", "d_goal", "reason", "time", "step"):
        assert info[key].shape == (4,)
        assert info["_" + key].dtype == bool and info["_" + key].all()
    assert info["reason"].dtype == object and info["step"].dtype == np.int64
    assert not info["_r_s"].flags.writeable  # one shared, constant mask
    _, _, _, _, later = env.step(np.zeros((4, 2)))
    assert later["_r_s"].all() and later["r_p"] is not info["r_p"]


def test_returned_arrays_are_fresh_copies():
    env = rlnav.RlnavVectorEnv("navigation", num_envs=2)
    obs0, _ = env.reset(seed=1)
    kept = obs0.copy()
    obs1, rewards1, *_ = env.step(np.ones((2, 2)))
    env.step(np.ones((2, 2)))
    assert np.array_equal(obs0, kept)
    assert not np.shares_memory(obs0, obs1)


def test_a_steps_arrays_never_change_and_are_freed_one_step_after_they_are_dropped():
    env = rlnav.RlnavVectorEnv("navigation", num_envs=3, num_threads=2)
    env.reset(seed=4)
    rng = np.random.default_rng(0)
    first = env.step(rng.uniform(-1, 1, (3, 2)))

    def arrays_of(result):  # everything but the masks (one shared read-only array by design)
        return [*result[:4], *(v for k, v in result[4].items() if not k.startswith("_"))]

    arrays = arrays_of(first)
    kept = [a.copy() for a in arrays]
    for _ in range(3):
        later = arrays_of(env.step(rng.uniform(-1, 1, (3, 2))))
        assert not any(np.shares_memory(a, b) for a in arrays for b in later)
    for a, k in zip(arrays, kept):
        assert np.array_equal(a, k) if a.dtype != object else list(a) == list(k)
    # The binding holds the last result until its next step's output arrays are made (so that
    # freeing them overlaps the stepping): one step later, a dropped result is gone.
    obs = weakref.ref(env.step(np.zeros((3, 2)))[0])
    assert obs() is not None
    env.step(np.zeros((3, 2)))
    assert obs() is None


def test_bad_actions_and_modes_raise_value_errors():
    env = rlnav.RlnavVectorEnv("navigation", num_envs=2)
    with pytest.raises(RuntimeError, match="before Reset"):
        env.step(np.zeros((2, 2)))
    env.reset(seed=1)
    with pytest.raises(ValueError, match=r"expected shape \(2, 2\), got \(2, 3\)"):
        env.step(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="env 1: expected finite values"):
        env.step(np.array([[0.0, 0.0], [np.inf, 0.0]]))
    with pytest.raises(ValueError, match="implements NEXT_STEP and SAME_STEP, got"):
        rlnav.RlnavVectorEnv("navigation", num_envs=2, autoreset_mode=AutoresetMode.DISABLED)
    with pytest.raises(RuntimeError, match="SAME_STEP only"):
        env._core.final_observation(0)


def test_seeds_past_two_to_the_64_and_too_many_envs_are_refused():
    core = rlnav.RlnavEnv("navigation").core
    vector = rlnav.RlnavVectorEnv("navigation", num_envs=4)
    # Env i is reset with seed + i: a seed whose last env would wrap is refused (it wrapped).
    with pytest.raises(ValueError, match=r"vector env: seed: 18446744073709551613 \+ 3 \(env i "
                                         r"is reset with seed \+ i\) passes 2\^64 - 1"):
        vector.reset(seed=2**64 - 3)
    vector.reset(seed=2**64 - 4)
    with pytest.raises(ValueError, match=r"seed: expected an int in \[0, 2\^64\)"):
        vector.reset(seed=2**64)
    with pytest.raises(ValueError, match=r"seed\[3\]: expected an int in \[0, 2\^64\), got -1"):
        vector.reset(seed=[1, 2, 3, -1])
    with pytest.raises(ValueError, match="vector env: num_envs: expected 1 to 1024, got 10000"):
        rlnav.RlnavVectorEnv("navigation", num_envs=10000)
    assert core is not None
