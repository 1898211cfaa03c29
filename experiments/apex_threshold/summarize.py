"""The time-to-threshold table of docs/distributed.md from the runs of run.py.

usage: summarize.py RUN_DIR [RUN_DIR ...]   (each holding evals.csv and summary.json)
"""
import csv
import json
import pathlib
import sys


def first(evals, score):
    for e in evals:
        if float(e["score"]) >= score:
            return f"{float(e['seconds']) / 60:.1f} min (ep {e['episode']})"
    return "—"


def main(argv):
    if not argv:
        sys.exit(__doc__)
    print("| run | collectors | outcome | episodes | minutes | env steps | updates | updates/s "
          "| first eval ≥ 0 | first eval ≥ 1000 | best eval | load (1 min) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for d in map(pathlib.Path, argv):
        s = json.loads((d / "summary.json").read_text())
        with open(d / "evals.csv") as f:
            evals = list(csv.DictReader(f))
        loads = [float(e["load1"]) for e in evals]
        minutes = s["wall_time_s"] / 60
        print(f"| {d.name} | {s['collectors']} | {s['outcome']} | {s['episodes']:,} | "
              f"{minutes:.1f} | {s['steps']:,} | {s['updates']:,} | "
              f"{s['updates'] / s['wall_time_s']:.0f} | {first(evals, 0)} | "
              f"{first(evals, 1000)} | {max(float(e['score']) for e in evals):.0f} | "
              f"{min(loads):.1f}–{max(loads):.1f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
