#!/usr/bin/env python3
"""Table 5.5 columns from the episode records of `rlnav run` on a triangle scenario.

usage: summarize.py RUN_DIR [RUN_DIR ...]

Per run directory: formation success (episode.csv's success: every follower in its slot with the
leader at the goal at one step, no follower failed), each follower's mean final slot error, the
episodes whose followers all end within 0.1 m of their slots, and robot-robot contacts (centre
distance <= the sum of the radii, any pair, any step).
"""
import csv
import glob
import math
import os
import sys


def summarize(run):
    episodes = sorted(glob.glob(os.path.join(run, "episodes", "ep*")))
    success = within = contacts = 0
    final = {}
    for ep in episodes:
        with open(os.path.join(ep, "episode.csv")) as f:
            meta = next(csv.DictReader(f))
        success += meta["success"] == "1"
        with open(os.path.join(ep, "robots.csv")) as f:
            rows = list(csv.DictReader(f))
        tracks = {}
        for r in rows:
            tracks.setdefault(r["robot"], []).append(r)
        followers = [n for n in tracks if tracks[n][0]["role"] == "follower"]
        errors = []
        for n in followers:
            last = tracks[n][-1]
            e = math.hypot(float(last["x_rel"]), float(last["y_rel"]))
            final.setdefault(n, []).append(e)
            errors.append(e)
        within += all(e <= 0.1 for e in errors)
        names = list(tracks)
        touched = False
        for k in range(len(tracks[names[0]])):
            for a in range(len(names)):
                for b in range(a + 1, len(names)):
                    ra, rb = tracks[names[a]][k], tracks[names[b]][k]
                    d = math.hypot(float(ra["x"]) - float(rb["x"]), float(ra["y"]) - float(rb["y"]))
                    touched = touched or d <= float(ra["radius"]) + float(rb["radius"])
        contacts += touched
    n = len(episodes)
    errors = ", ".join(f"{k} {sum(v) / len(v):.3f} m" for k, v in sorted(final.items()))
    print(f"{run}: {n} episodes, formation success {100.0 * success / n:.0f} %, "
          f"all followers within 0.1 m at the end {100.0 * within / n:.0f} %, "
          f"episodes with robot-robot contact {contacts}, mean final slot error: {errors}")


for run in sys.argv[1:]:
    summarize(run)
