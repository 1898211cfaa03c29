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
