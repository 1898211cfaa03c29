"""A Table 5.1 sweep with rlnav.distributed on a local cluster of 2 one-CPU worker nodes: SAC and
TD3 on `navigation` with the fast settings of docs/results.md (batch 128, an update every 2
steps), 3 seeds each, 300 episodes (or the threshold); each final policy evaluated on the 10
Table 5.1 starts; the table as mean ± std over the seeds (docs/distributed.md).

Usage (from the repository root, after the release build):
  PYTHONPATH=build/release/python RLNAV_CLI=build/release/tools/rlnav \
    nice -n 10 .venv/bin/python experiments/distributed_sweep/run.py STORAGE

Writes STORAGE/<trial>/ (the trainer's directories, checkpoints included) and, next to this
script, table.md, events.csv (the reports the driver received with an evaluation score, and the
trials' starts and ends, with their arrival times in s) and
trials.json (per trial: the nodes it ran on, its summary and its metrics).
"""

import csv
import json
import os
import pathlib
import sys
import time

os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"  # loopback only
os.environ["RAY_USAGE_STATS_ENABLED"] = "0"

import ray  # noqa: E402
from ray.cluster_utils import Cluster  # noqa: E402

import rlnav.distributed as rd  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent


def main() -> None:
    storage = pathlib.Path(sys.argv[1])
    cluster = Cluster(initialize_head=True, connect=False,
                      head_node_args={"num_cpus": 0, "include_dashboard": False})
    events = []
    started = time.monotonic()
    try:
        for _ in range(2):
            cluster.add_node(num_cpus=1)
        cluster.wait_for_nodes()
        ray.init(address=cluster.address, log_to_driver=False)
        trials = rd.grid(["navigation"], ["sac", "td3"], seeds=[1, 2, 3], batch=[128],
                         update_every=[2], max_episodes=[300])

        def report(event):
            events.append({"t": round(time.monotonic() - started, 1), **event})
            if event["event"] != "episode" or event["eval_score"] is not None:
                print(events[-1], flush=True)

        results = rd.sweep(trials, storage, on_report=report)
    finally:
        ray.shutdown()
        cluster.shutdown()
    table = rd.table_markdown(rd.table(results))
    print(table)
    (HERE / "table.md").write_text(table)
    with (HERE / "events.csv").open("w", newline="") as f:
        keys = ["t", "trial", "event", "node", "resumed_from", "episode", "reward", "eval_score"]
        writer = csv.DictWriter(f, fieldnames=keys)
        writer.writeheader()
        # The episodes with an evaluation, and the starts and ends (every episode's report is
        # printed as it arrives, above, but would make a large file).
        writer.writerows(e for e in events
                         if e["event"] != "episode" or e["eval_score"] is not None)
    (HERE / "trials.json").write_text(json.dumps(
        [{"trial": r.trial.name, "attempts": r.attempts, "summary": r.summary,
          "metrics": r.metrics} for r in results], indent=1) + "\n")
    print(f"sweep wall time {time.monotonic() - started:.0f} s")


if __name__ == "__main__":
    main()
