"""Time to the leader_train threshold (1600) with train_apex and K collectors (issue 13, part 3).

    PYTHONPATH=build/release/python .venv/bin/python experiments/apex_threshold/run.py K OUT \
        [--seed S] [--max-minutes M] [--batch-size B] [--updates-per-step U|none]

Runs rlnav.distributed.train_apex on a local Ray session of this machine's cores, writes the
run's files to OUT (train_log.csv, summary.json, policies) and OUT/evals.csv: one row per
in-training evaluation with the episode, env steps, updates, wall seconds, score and the load
average when it was taken.
"""
import argparse
import csv
import math
import os
import pathlib
import sys

import rlnav.distributed as rd


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("collectors", type=int)
    p.add_argument("out")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--max-minutes", type=float, default=60.0)
    p.add_argument("--batch-size", type=int, default=128)
    p.add_argument("--updates-per-step", default="1")
    a = p.parse_args()
    ups = None if a.updates_per_step == "none" else float(a.updates_per_step)
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    evals = open(out / "evals.csv", "w", newline="")
    w = csv.writer(evals)
    w.writerow(["episode", "env_steps", "updates", "seconds", "score", "load1"])

    def progress(p: dict) -> None:
        if not math.isnan(p["eval_score"]):
            w.writerow([p["episode"], p["env_steps"], p["updates"], f"{p['seconds']:.1f}",
                        f"{p['eval_score']:.2f}", f"{os.getloadavg()[0]:.2f}"])
            evals.flush()

    r = rd.train_apex("leader_train", collectors=a.collectors, out=out / "run", seed=a.seed,
                      batch_size=a.batch_size, updates_per_step=ups,
                      max_seconds=a.max_minutes * 60, on_progress=progress, force=True)
    evals.close()
    print(f"collectors={a.collectors} outcome={r.outcome} episodes={r.episodes} "
          f"env_steps={r.env_steps} updates={r.updates} seconds={r.seconds:.1f} "
          f"threshold_episode={r.threshold_episode} threshold_seconds={r.threshold_seconds:.1f} "
          f"best={max((e[4] for e in r.eval_scores), default=math.nan):.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
