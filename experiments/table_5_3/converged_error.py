"""Where a follower_deploy evaluation's converged tracking error (SPEC §8: the mean slot error
after first reaching 0.1 m) comes from, per episode: the step it first reaches 0.1 m, the
episode's length, its converged error, and the fastest the slot moved (m/s) from then on, against
the follower's v_max. A slot moving faster than v_max would force the error up; slower, nothing
physical stops the follower tracking it.

    python3 experiments/table_5_3/converged_error.py RUN_DIR [V_MAX]

RUN_DIR: an `rlnav eval follower_deploy` output (episodes/epNNN/robots.csv, or records/epNNN/
robots.csv before issue 28); V_MAX default 2.0.
"""

import csv
import glob
import math
import statistics
import sys


def episode(path, v_max):
    leader, follower = [], []
    for row in csv.DictReader(open(path)):
        (leader if row["role"] == "leader" else follower).append(row)
    dt = float(leader[1]["t"]) - float(leader[0]["t"])
    slot = [(float(r["x"]) - math.cos(float(r["theta"])), float(r["y"]) - math.sin(float(r["theta"])))
            for r in leader]  # the slot 1 m behind the leader
    error = [math.hypot(float(r["x_rel"]), float(r["y_rel"])) for r in follower]
    first = next((i for i, e in enumerate(error) if e <= 0.1), None)
    if first is None:
        return None
    speeds = [math.hypot(slot[i + 1][0] - slot[i][0], slot[i + 1][1] - slot[i][1]) / dt
              for i in range(first, len(slot) - 1)]
    converged = statistics.fmean(error[first:])
    return first, len(error) - 1, converged, max(speeds, default=0.0), sum(s > v_max for s in speeds)


def main():
    root = sys.argv[1]
    v_max = float(sys.argv[2]) if len(sys.argv) > 2 else 2.0
    rows = []
    print("episode  first<=0.1m  steps  converged_error_m  max_slot_speed_m_s  steps_slot>v_max")
    paths = sorted(glob.glob(f"{root}/episodes/ep*/robots.csv"))
    for path in paths or sorted(glob.glob(f"{root}/records/ep*/robots.csv")):
        r = episode(path, v_max)
        name = path.split("/")[-2]
        if r is None:
            print(f"{name}  never")
            continue
        rows.append(r)
        print(f"{name}  {r[0]:11d}  {r[1]:5d}  {r[2]:17.3f}  {r[3]:18.2f}  {r[4]:16d}")
    errors = [r[2] for r in rows]
    print(f"mean converged error {statistics.fmean(errors):.3f} m, median "
          f"{statistics.median(errors):.3f} m over {len(rows)} episodes; fastest slot after "
          f"convergence {max(r[3] for r in rows):.2f} m/s, steps faster than v_max "
          f"{sum(r[4] for r in rows)}")


if __name__ == "__main__":
    main()
