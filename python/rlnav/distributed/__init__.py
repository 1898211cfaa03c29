"""rlnav on a Ray cluster (docs/distributed.md): large evaluations and training sweeps.

    import rlnav.distributed as rd
    rd.connect("head-node:6379")                                    # or None: a local Ray
    result = rd.evaluate("navigation", "navigation_sac.policy", episodes=2000)
    trials = rd.grid(["navigation"], ["sac", "td3"], seeds=range(5))
    results = rd.sweep(trials, storage="/nfs/sweep")                 # a directory every node sees
    print(rd.table_markdown(rd.table(results)))                      # Table 5.1, mean +- std
    run = rd.train_apex("leader_train", collectors=2, out="runs/apex")  # Ape-X SAC training

Needs Ray (``pip install .[distributed]``); ``import rlnav`` alone does not import it.
"""

from rlnav.distributed._cluster import (
    ClusterError,
    DistributedError,
    TrialError,
    WorkerError,
    connect,
)
from rlnav.distributed.apex import ApexResult, collect, train_apex
from rlnav.distributed.evaluate import Evaluation, Interrupted, evaluate
from rlnav.distributed.sweep import (
    TABLE_COLUMNS,
    Trial,
    TrialResult,
    grid,
    load_results,
    sweep,
    table,
    table_markdown,
)

__all__ = [
    "ApexResult", "ClusterError", "DistributedError", "Evaluation", "Interrupted", "TABLE_COLUMNS",
    "Trial",
    "TrialError", "TrialResult", "WorkerError", "collect", "connect", "evaluate", "grid",
    "load_results", "sweep", "table", "table_markdown", "train_apex",
]
