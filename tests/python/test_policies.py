"""rlnav.policies: shipped policies and the encoder from Python, and the evaluation protocol."""

import json
import subprocess

import numpy as np
import pytest

import rlnav


def test_evaluate_the_shipped_sac_agent_in_three_lines_as_rlnav_eval_does(rlnav_cli, tmp_path):
    metrics = rlnav.evaluate("navigation", "navigation_sac.policy")  # Table 5.1 protocol
    assert metrics["episodes"] == 10 and metrics["success_rate"] == 1.0
    assert round(metrics["reward_mean"], 2) == 520.62  # docs/results.md, Table 5.1
    out = tmp_path / "eval"
    subprocess.run([rlnav_cli, "eval", "navigation", "--policy", "navigation_sac.policy",
                    "--out", out, "--no-images"], check=True, capture_output=True)
    cpp = json.loads((out / "metrics.json").read_text())
    for key, value in cpp.items():
        if value is None:
            assert np.isnan(metrics[key]), key
        else:
            assert metrics[key] == value, key  # %.17g round-trips: bit-equal


@pytest.mark.parametrize("shield", [True, False])
def test_evaluate_a_follower_with_and_without_its_shield_as_rlnav_eval_does(rlnav_cli, tmp_path,
                                                                            shield):
    """follower_deploy's first two trials: the second is a follower-leader contact without the
    scenario's follower shield and a success inside it; rlnav.evaluate takes the shield as rlnav
    eval does (by default; shield=False as --no-shield), to the bit."""
    metrics = rlnav.evaluate("follower_deploy", "follower_sac.policy", episodes=2, shield=shield)
    assert metrics["success_rate"] == (1.0 if shield else 0.5)
    out = tmp_path / "eval"
    subprocess.run([rlnav_cli, "eval", "follower_deploy", "--policy", "follower_sac.policy",
                    "--episodes", "2", "--out", out, "--no-images"]
                   + ([] if shield else ["--no-shield"]), check=True, capture_output=True)
    cpp = json.loads((out / "metrics.json").read_text())
    for key, value in cpp.items():
        if value is None:
            assert np.isnan(metrics[key]), key
        else:
            assert metrics[key] == value, key
    with pytest.raises(ValueError, match="scenario 'navigation' has no follower_shield"):
        rlnav.evaluate("navigation", "navigation_sac.policy", episodes=1, shield=True)


def test_act_batch_equals_act_row_by_row():
    policy = rlnav.load_policy("navigation_sac.policy")
    assert policy.observation_dim == 6
    obs = np.random.default_rng(0).uniform(-2, 2, size=(5, 6))
    batch = policy.act_batch(obs)
    assert batch.shape == (5, 2)
    for i in range(5):
        assert np.array_equal(batch[i], policy.act(obs[i]))
    assert np.all(np.abs(batch) <= 1.0)
    assert not np.array_equal(batch[0], batch[1])


def test_policy_errors_name_the_problem():
    policy = rlnav.load_policy("navigation_sac.policy")
    with pytest.raises(ValueError, match="observation"):
        policy.act(np.zeros(5))
    with pytest.raises(ValueError, match=r"expected shape \(batch, 6\), got \(2, 3\)"):
        policy.act_batch(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="no_such.policy"):
        rlnav.load_policy("no_such.policy")


def test_leader_policy_drives_the_leader_env():
    policy = rlnav.load_policy("leader_sac.policy")
    records = rlnav.run_episodes("leader_deploy", policy, episodes=1)
    assert len(records) == 1 and records[0].robots[0].role == "leader"
    assert records[0].num_steps > 10


def test_encoder_maps_edge_rows_to_16_values_in_the_open_unit_interval():
    encoder = rlnav.load_encoder()
    assert (encoder.input_rows, encoder.latent_dim) == (10, 16)
    padding = np.tile([0.0, 0.0, 10.0], (10, 1))  # no obstacle in range (SPEC §4 padding)
    near = padding.copy()
    near[-1] = [0.3, 0.1, 0.2]  # one obstacle 0.2 m away, nearest last
    z_far, z_near = encoder.encode(padding), encoder.encode(near)
    assert z_far.shape == (16,) and np.all(np.abs(z_far) < 1.0)
    assert not np.allclose(z_far, z_near)
    batch = encoder.encode(np.stack([padding, near]))
    assert batch.shape == (2, 16)
    assert np.array_equal(batch[0], z_far) and np.array_equal(batch[1], z_near)
    with pytest.raises(ValueError, match=r"expected shape \(10, 3\) or \(batch, 10, 3\)"):
        encoder.encode(np.zeros((9, 3)))


def test_one_policy_shared_by_two_threads_gives_each_its_own_action():
    """Issue 29: a Policy called from two threads sometimes returned the other thread's action
    (19 in about 1 M calls); each call now writes its own output."""
    import threading

    policy = rlnav.load_policy("navigation_sac.policy")
    observations = [np.array([0.5, -0.3, 0.1, 0.0, 1.0, 0.0]),
                    np.array([-1.2, 0.8, 0.4, -0.5, 0.0, -1.0])]
    expected = [policy.act(o) for o in observations]
    assert not np.array_equal(expected[0], expected[1])
    wrong = [0, 0]

    def call(k):
        o, e = observations[k], expected[k]
        for _ in range(60000):
            if not np.array_equal(policy.act(o), e):
                wrong[k] += 1

    threads = [threading.Thread(target=call, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert wrong == [0, 0]


def test_non_finite_inputs_are_refused_by_name():
    policy = rlnav.load_policy("navigation_sac.policy")
    with pytest.raises(ValueError, match="observation: expected finite values, got nan at flat "
                                         "index 2"):
        policy.act(np.array([0.5, -0.3, np.nan, 0.0, 1.0, 0.0]))
    with pytest.raises(ValueError, match="observations: expected finite values, got inf"):
        policy.act_batch(np.array([[0.5, -0.3, 0.1, np.inf, 1.0, 0.0]]))
    encoder = rlnav.load_encoder()
    edges = np.zeros((10, 3))
    edges[:, 2] = 10.0
    edges[9, 0] = np.nan
    with pytest.raises(ValueError, match="edges: expected finite values, got nan at flat index 27"):
        encoder.encode(edges)
    env = rlnav.RlnavEnv("follower_deploy")
    obs, _ = env.reset(seed=1)
    shield = rlnav.FollowerShield(env)
    with pytest.raises(ValueError, match="action: expected finite values"):
        shield.filter(0, obs, np.array([np.nan, 0.0]))
    bad = obs.copy()
    bad[0] = np.inf
    with pytest.raises(ValueError, match="observation: expected finite values"):
        shield.filter(0, bad, np.array([0.0, 0.0]))
    with pytest.raises(ValueError, match=r"agent: 'ghost' is not an agent of the env"):
        shield.filter("ghost", obs, np.array([0.0, 0.0]))


def test_numpy_integers_are_ints_for_episodes_and_seeds():
    by_int = rlnav.evaluate("navigation", "go-to-goal", episodes=2, seeds=[3, 5])
    by_numpy = rlnav.evaluate("navigation", "go-to-goal", episodes=np.int64(2),
                              seeds=np.array([3, 5], dtype=np.uint64))
    assert json.dumps(by_int) == json.dumps(by_numpy)
    with pytest.raises(TypeError, match="episodes: expected an int, got True"):
        rlnav.evaluate("navigation", "go-to-goal", episodes=True)
    with pytest.raises(ValueError, match="episodes: expected 1 to 10000, got 9223372036854775808"):
        rlnav.evaluate("navigation", "go-to-goal", episodes=2**63)
