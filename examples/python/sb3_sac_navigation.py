"""Stable-Baselines3 SAC on rlnav/Navigation-v0 with the thesis's settings, trained to the Table 5.1
threshold the way `rlnav train navigation --algo sac` is, then evaluated with rlnav's Table 5.1
protocol (docs/python.md has the measured comparison).

Needs torch and stable-baselines3 (not rlnav dependencies):
    python -m venv /tmp/sb3 && /tmp/sb3/bin/pip install torch stable-baselines3 <rlnav>
    /tmp/sb3/bin/python examples/python/sb3_sac_navigation.py [--max-minutes 45] [--out DIR]

Settings (scenarios/navigation.yaml, Tables 4.3-4.4): 3 x 128 ReLU actor and critics, actor and
entropy learning rate 1e-4, critic 1e-3, batch 512, replay 10^6, 512 uniform warm-up actions, one
update per step, tau 0.005, gamma 0.99, initial alpha 1, target entropy -2, one CPU thread. Every
50 episodes 10 deterministic episodes reset with seeds 1,000,000 + i; training stops when their
mean reward reaches 505. SB3 clips no gradients (rlnav clips each network's at an L2 norm of 5).
"""

import argparse
import json
import pathlib
import time

import gymnasium
import numpy as np
import torch
from stable_baselines3 import SAC
from stable_baselines3.common.callbacks import BaseCallback

import rlnav

STOP_SCORE = 505.0
EVAL_EVERY = 50
EVAL_EPISODES = 10
EVAL_SEED = 1_000_000


class ThesisSAC(SAC):
    """SB3's SAC with the thesis's separate learning rates (SB3 applies one to every optimiser)."""

    def _update_learning_rate(self, optimizers) -> None:
        rates = {id(self.actor.optimizer): 1e-4, id(self.critic.optimizer): 1e-3}
        if self.ent_coef_optimizer is not None:
            rates[id(self.ent_coef_optimizer)] = 1e-4
        for optimizer in optimizers if isinstance(optimizers, list) else [optimizers]:
            for group in optimizer.param_groups:
                group["lr"] = rates[id(optimizer)]


class Deterministic:
    """An SB3 model as an rlnav policy (act(obs) -> action), for rlnav.evaluate."""

    def __init__(self, model):
        self.model = model

    def act(self, obs):
        return self.model.predict(obs, deterministic=True)[0].astype(np.float64)


def evaluate(policy, env) -> float:
    total = 0.0
    for i in range(EVAL_EPISODES):
        obs, _ = env.reset(seed=EVAL_SEED + i)
        while True:
            obs, reward, terminated, truncated, _ = env.step(policy.act(obs))
            total += reward
            if terminated or truncated:
                break
    return total / EVAL_EPISODES


class StopAtThreshold(BaseCallback):
    def __init__(self, max_seconds: float, log: list):
        super().__init__()
        self.eval_env = rlnav.RlnavEnv("navigation")
        self.max_seconds = max_seconds
        self.log = log
        self.episodes = 0
        self.start = time.perf_counter()
        self.reached = None

    def _on_step(self) -> bool:
        for done in self.locals["dones"]:
            if not done:
                continue
            self.episodes += 1
            if self.episodes % EVAL_EVERY == 0:
                score = evaluate(Deterministic(self.model), self.eval_env)
                elapsed = time.perf_counter() - self.start
                self.log.append({"episode": self.episodes, "env_steps": self.num_timesteps,
                                 "seconds": elapsed, "eval_mean": score})
                print(f"episode {self.episodes} steps {self.num_timesteps} "
                      f"{elapsed / 60:.1f} min eval {score:.2f}", flush=True)
                if score >= STOP_SCORE:
                    self.reached = self.log[-1]
                    return False
        return time.perf_counter() - self.start < self.max_seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--max-minutes", type=float, default=45.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("runs/sb3_sac_navigation"))
    args = parser.parse_args()
    torch.set_num_threads(1)
    env = gymnasium.make("rlnav/Navigation-v0")
    model = ThesisSAC(
        "MlpPolicy", env, learning_rate=1e-3, buffer_size=1_000_000, learning_starts=512,
        batch_size=512, tau=0.005, gamma=0.99, train_freq=1, gradient_steps=1,
        ent_coef="auto_1.0", target_entropy=-2.0, seed=args.seed, device="cpu", verbose=0,
        policy_kwargs={"net_arch": [128, 128, 128]})
    log: list = []
    callback = StopAtThreshold(args.max_minutes * 60, log)
    model.learn(total_timesteps=10_000 * 300, callback=callback)
    table = rlnav.evaluate("navigation", Deterministic(model))  # Table 5.1: the 10 unseen starts
    args.out.mkdir(parents=True, exist_ok=True)
    model.save(args.out / "sac_model")
    summary = {"reached": callback.reached, "episodes": callback.episodes,
               "env_steps": model.num_timesteps,
               "minutes": (time.perf_counter() - callback.start) / 60, "evaluations": log,
               "table_5_1": table}
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2))
    print(json.dumps({k: summary[k] for k in ("reached", "episodes", "env_steps", "minutes")}))
    print(f"Table 5.1: success {100 * table['success_rate']:.0f} %, reward "
          f"{table['reward_mean']:.2f} +- {table['reward_std']:.2f}, settling "
          f"{table['settling_time_mean']:.2f} s")


if __name__ == "__main__":
    main()
