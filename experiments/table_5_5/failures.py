#!/usr/bin/env python3
"""What ended each formation episode of `rlnav run`: its first failure, by cause.

usage: failures.py RUN_DIR [RUN_DIR ...]

Per run directory, one line: the episodes that succeeded (episode.csv's success), and for each
other episode the first thing that went wrong, at the earliest step: a follower hitting an
obstacle (r_c paid with d_min <= 0.1 m), a leader-follower or follower-follower contact (centre
distance <= 0.2 m, the sum of the radii), a follower past the +-5 m relative bound (r_c paid
otherwise), the leader failing (episode reason leader_failed), or the time limit.
"""
import csv
import glob
import math
import os
import sys
from collections import Counter, defaultdict

CONTACT = 0.2 + 1e-9  # m, two robots of radius 0.1
OBSTACLE = 0.1  # m, the follower's collision distance


def first_failure(steps):
    for step in sorted(steps):
        robots = list(steps[step].values())
        for i, a in enumerate(robots):
            for b in robots[i + 1:]:
                d = math.hypot(float(a["x"]) - float(b["x"]), float(a["y"]) - float(b["y"]))
                if d <= CONTACT:
                    roles = sorted((a["role"], b["role"]))
                    return "contact " + "-".join(roles)
        for r in robots:
            if r["role"] == "follower" and r["r_c"] not in ("", "0"):
                return "obstacle" if float(r["d_min"]) <= OBSTACLE else "boundary"
    return None


def causes(run):
    count = Counter()
    for ep in sorted(glob.glob(os.path.join(run, "episodes", "ep*"))):
        with open(os.path.join(ep, "episode.csv")) as f:
            meta = next(csv.DictReader(f))
        if meta["success"] == "1":
            count["success"] += 1
            continue
        steps = defaultdict(dict)
        with open(os.path.join(ep, "robots.csv")) as f:
            for r in csv.DictReader(f):
                steps[int(r["step"])][r["robot"]] = r
        count[first_failure(steps) or meta["reason"]] += 1
    return count


ORDER = ["success", "obstacle", "contact follower-leader", "contact follower-follower",
         "boundary", "leader_failed", "time_limit"]


def main(argv):
    if not argv:
        sys.exit(__doc__)
    for run in argv:
        c = causes(run)
        n = sum(c.values())
        keys = ORDER + sorted(k for k in c if k not in ORDER)
        print(f"{run}: {n} episodes, " + ", ".join(f"{k} {c[k]}" for k in keys if c[k]))


if __name__ == "__main__":
    main(sys.argv[1:])
