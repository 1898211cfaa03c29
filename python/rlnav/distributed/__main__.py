"""``python -m rlnav.distributed evaluate|sweep|table``: the API from a shell (docs/distributed.md).

    python -m rlnav.distributed evaluate navigation --policy navigation_sac.policy \\
        --episodes 2000 --address HEAD:6379 --out runs/nav_2000
    python -m rlnav.distributed sweep navigation --algo sac td3 ddpg --seeds 1 2 3 4 5 \\
        --param max-episodes=500 --storage /shared/sweep --address HEAD:6379
    python -m rlnav.distributed table /shared/sweep

Exit codes: 0 success, 2 bad arguments, 1 a distributed error (the message says which).
"""

from __future__ import annotations

import argparse
import json
import math
import sys


def _param(text: str) -> tuple[str, list[str]]:
    key, sep, values = text.partition("=")
    if not sep or not key or not values:
        raise argparse.ArgumentTypeError(f"expected FLAG=V1[,V2...], got {text!r}")
    return key.lstrip("-"), values.split(",")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rlnav.distributed", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)

    ev = commands.add_parser("evaluate", help="rlnav eval's episodes on the cluster")
    ev.add_argument("scenario")
    ev.add_argument("--policy", default="default",
                    help="a .policy file, a shipped model's name, go-to-goal, apf, dwa, follow, "
                         "random, or default (the best shipped policy; as rlnav eval --policy)")
    ev.add_argument("--episodes", type=int, help="random-start episodes (rlnav eval --episodes)")
    ev.add_argument("--seeds", type=int, nargs="+",
                    help="one seed per episode, or with --episodes the first seed")
    ev.add_argument("--out",
                    help="write episodes/epNNN/ and metrics.json here (the layout of rlnav eval)")
    ev.add_argument("--force", action="store_true", help="replace an earlier evaluation in --out")
    ev.add_argument("--no-shield", action="store_true",
                    help="without the scenario's follower_shield (rlnav eval --no-shield)")
    ev.add_argument("--workers", type=int, help="actors, one CPU each (default: every CPU)")
    ev.add_argument("--address", help="the cluster (host:port; default: a local Ray)")

    sw = commands.add_parser("sweep", help="rlnav train trials on the cluster, then the table")
    sw.add_argument("scenarios", nargs="+")
    sw.add_argument("--algo", nargs="+", default=["sac"])
    sw.add_argument("--seeds", type=int, nargs="+", default=[1])
    sw.add_argument("--param", type=_param, action="append", default=[],
                    help="an rlnav train flag and its values, e.g. actor-lr=1e-4,3e-4 (repeatable)")
    sw.add_argument("--storage", required=True, help="the trials' directory, seen by every node")
    sw.add_argument("--cli", help="the rlnav program on the workers (default: $RLNAV_CLI or PATH)")
    sw.add_argument("--address", help="the cluster (host:port; default: a local Ray)")

    tb = commands.add_parser("table", help="Table 5.1 columns (mean ± std over seeds) of a sweep")
    tb.add_argument("storage")
    tb.add_argument("--json", action="store_true", help="the rows as JSON instead of markdown")
    args = parser.parse_args(argv)

    import rlnav.distributed as rd

    try:
        if args.command == "evaluate":
            seeds = args.seeds
            if seeds is not None and len(seeds) == 1 and args.episodes is not None:
                seeds = seeds[0]
            result = rd.evaluate(args.scenario, args.policy, episodes=args.episodes, seeds=seeds,
                                 out=args.out, force=args.force, workers=args.workers,
                                 address=args.address,
                                 shield=False if args.no_shield else None)
            print(result.metrics_json, end="")
            nodes = ", ".join(f"{n[:8]}: {c}" for n, c in sorted(result.episodes_per_node.items()))
            print(f"{len(result.records)} episodes in {result.seconds:.1f} s on "
                  f"{len(result.episodes_per_node)} nodes ({nodes})", file=sys.stderr)
        elif args.command == "sweep":
            params = {key.replace("-", "_"): values for key, values in args.param}
            trials = rd.grid(args.scenarios, args.algo, args.seeds, **params)

            def report(event):
                if event["event"] == "start":
                    print(f"{event['trial']}: started on {event['node'][:8]}, from episode "
                          f"{event['resumed_from']}", file=sys.stderr)
                elif event["event"] == "episode" and event["eval_score"] is not None:
                    print(f"{event['trial']}: episode {event['episode']} eval "
                          f"{event['eval_score']:.2f}", file=sys.stderr)
            results = rd.sweep(trials, args.storage, cli=args.cli, address=args.address,
                               on_report=report)
            print(rd.table_markdown(rd.table(results)), end="")
        else:
            results = rd.load_results(args.storage)
            if not results:
                raise ValueError(f"{args.storage}: no finished trials (*/trial.json with "
                                 "train/summary.json)")
            rows = rd.table(results)
            if args.json:
                def plain(value):
                    if isinstance(value, tuple):
                        mean, std, n = value
                        return {"mean": None if math.isnan(mean) else mean,
                                "std": None if math.isnan(std) else std, "n": n}
                    return value
                print(json.dumps([{k: plain(v) for k, v in row.items()} for row in rows],
                                 indent=1))
            else:
                print(rd.table_markdown(rows), end="")
    except (ValueError, TypeError, FileNotFoundError, FileExistsError) as e:
        print(f"rlnav.distributed: error: {e}", file=sys.stderr)
        return 2
    except rd.DistributedError as e:
        print(f"rlnav.distributed: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    except rd.Interrupted as e:
        print(f"rlnav.distributed: {e}", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
