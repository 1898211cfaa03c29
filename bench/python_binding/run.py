"""Times one reset/step-sized call through nanobind and through pybind11 (see step_shape.h).

Usage: run.py BUILD_DIR OUT_CSV. Each call is timed in 7 rounds of 100,000 calls, alternating the two
bindings round by round so that load on the shared machine affects both alike; the CSV has the
minimum and the median over the rounds, in nanoseconds per call. The calls:

  noop         a method call with no arguments and no result
  action       a 2-element float64 array in (the action a step takes)
  observation  a fresh 6-element float64 array out (the observation a step returns)
  info         a dict of 8 entries whose keys are made at each call
  cached_info  the same dict with keys made once (what rlnav's binding does)
  release      releasing and re-acquiring the GIL (done around every C++ step)
  step         all of it: action in, GIL released, toy step, (obs, reward, terminated,
               truncated, info) out -- the shape of an env step
"""

import csv
import importlib.metadata
import os
import statistics
import sys
import timeit

import numpy as np

sys.path.insert(0, sys.argv[1])
import nanobind_step  # noqa: E402
import pybind11_step  # noqa: E402

CALLS = 100_000
ROUNDS = 7


def main() -> None:
    action = np.array([0.3, -0.2])
    envs = {"nanobind": nanobind_step.StepShape(), "pybind11": pybind11_step.StepShape()}
    versions = {name: importlib.metadata.version(name) for name in envs}
    calls = {
        "noop": lambda env: (lambda: env.noop()),
        "action": lambda env: (lambda: env.action(action)),
        "observation": lambda env: (lambda: env.observation()),
        "info": lambda env: (lambda: env.info()),
        "release": lambda env: (lambda: env.release()),
        "cached_info": lambda env: (lambda: env.cached_info()),
        "step": lambda env: (lambda: env.step(action)),
    }
    times = {(b, c): [] for b in envs for c in calls}
    for _ in range(ROUNDS):
        for call, make in calls.items():
            for binding, env in envs.items():
                seconds = timeit.timeit(make(env), number=CALLS)
                times[(binding, call)].append(seconds / CALLS * 1e9)
    out = sys.argv[2]
    tmp = f"{out}.{os.getpid()}.tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["binding", "version", "call", "ns_per_call_min", "ns_per_call_median",
                    "rounds", "calls_per_round", "load_average_1min"])
        for (binding, call), values in times.items():
            w.writerow([binding, versions[binding], call, f"{min(values):.1f}",
                        f"{statistics.median(values):.1f}", ROUNDS, CALLS,
                        f"{os.getloadavg()[0]:.2f}"])
    os.replace(tmp, out)
    for (binding, call), values in times.items():
        print(f"{binding:9s} {call:5s} min {min(values):7.1f} ns  median "
              f"{statistics.median(values):7.1f} ns")


if __name__ == "__main__":
    main()
