"""rlnav.records: episode records, metrics and figures from Python."""

import numpy as np
import pytest

import rlnav


def recorded_episode(scenario="leader_train", steps=25, seed=3):
    env = rlnav.RlnavEnv(scenario, record=True)
    env.reset(seed=seed)
    for k in range(steps):
        env.step(np.array([0.8, 0.3 * np.cos(0.2 * k)]))
    return env.episode_record()


def test_a_written_record_reads_back_bit_for_bit(tmp_path):
    record = recorded_episode()
    record.write(tmp_path / "ep")
    back = rlnav.read_record(tmp_path / "ep")
    assert (back.env, back.seed, back.num_steps, back.num_obstacles) == ("leader", 3, 26, 5)
    assert np.array_equal(back.times, record.times)
    for field in ("x", "y", "theta", "v", "omega", "d_min", "reward"):
        assert np.array_equal(getattr(back.robots[0], field), getattr(record.robots[0], field))
    assert np.array_equal(back.obstacle_centers(0), record.obstacle_centers(0))
    assert back.obstacle_centers(0)[-1, 0] > back.obstacle_centers(0)[0, 0]  # obstacle 1 moves +x
    assert back.robots[0].term_names == record.robots[0].term_names


def test_record_columns_match_the_steps_taken():
    record = recorded_episode(scenario="navigation", steps=10)
    robot = record.robots[0]
    assert robot.role == "robot" and robot.agent
    assert robot.x.shape == (11,) and robot.terms.shape == (11, 6)
    assert np.array_equal(robot.a_force[1:], np.full(10, 0.8))
    assert robot.a_force[0] == 0.0
    assert np.allclose(robot.terms.sum(axis=1)[1:], robot.reward[1:], atol=1e-12)
    assert np.allclose(np.diff(record.times), 0.1)


def test_metrics_of_records():
    records = [recorded_episode(scenario="navigation", steps=5, seed=s) for s in (1, 2)]
    m = rlnav.metrics(records)
    assert m["episodes"] == 2 and m["success_rate"] == 0.0
    rewards = [r.robots[0].reward[1:].sum() for r in records]
    assert m["reward_mean"] == pytest.approx(np.mean(rewards), abs=1e-9)
    assert m["path_length_mean"] > 0.0


def test_figures_are_rgb_images_and_written_as_png(tmp_path):
    records = [recorded_episode(seed=s) for s in (1, 2)]
    image = rlnav.trajectory_image(records, labels=["a", "b"], path=tmp_path / "t.png",
                                   size=(600, 450))
    assert image.shape == (450, 600, 3) and image.dtype == np.uint8
    assert (tmp_path / "t.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    series = rlnav.time_series_image(records[0], panels=["x", "v"], size=(500, 400))
    assert series.shape == (400, 500, 3)
    assert len(np.unique(series.reshape(-1, 3), axis=0)) > 5
    with pytest.raises(ValueError, match="labels|label"):
        rlnav.trajectory_image(records, labels=["only one"])
    with pytest.raises(ValueError):
        rlnav.time_series_image(records[0], panels=["speed"])


def test_reading_a_missing_record_is_a_clear_error(tmp_path):
    with pytest.raises((ValueError, RuntimeError), match="episode.csv"):
        rlnav.read_record(tmp_path / "nothing")
