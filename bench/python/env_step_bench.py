"""Step rates of rlnav's envs from Python against the C++ rates of the same run (issue 12 targets:
single env >= 0.5x C++; native vector env of 16 navigation envs >= 0.9x C++ VectorEnv and >= 5x
Gymnasium's SyncVectorEnv over the same envs), with 1 and with 2 threads.

Usage: env_step_bench.py OUT_CSV [VECTOR_ENV_BENCH]. VECTOR_ENV_BENCH is the C++ benchmark
program (default build/release/bench/vector_env_bench); its navigation/step and
vector_env/navigation/envs:16/threads:{1,2} rows are run in the same session, interleaved with the
Python rounds, so that the shared machine's load affects both alike. The CSV has the median
over ROUNDS rounds of each rate (for C++, of Google Benchmark's per-round medians) and the median
of the per-round ratios.
"""

import csv
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time

import gymnasium
import numpy as np
from gymnasium.vector import SyncVectorEnv

import rlnav

ROUNDS = 7
SINGLE_STEPS = 20_000
VECTOR_STEPS = 2_000
NUM_ENVS = 16
ROOT = pathlib.Path(__file__).resolve().parents[2]


def action_table(n):
    rng = np.random.default_rng(1)
    return [rng.uniform(-1, 1, size=n) for _ in range(64)]


def single_rate(env) -> float:
    actions = action_table(2)
    env.reset(seed=1)
    start = time.perf_counter()
    for k in range(SINGLE_STEPS):
        _, _, terminated, truncated, _ = env.step(actions[k % 64])
        if terminated or truncated:
            env.reset()
    return SINGLE_STEPS / (time.perf_counter() - start)


def vector_rate(env) -> float:
    actions = [a.reshape(NUM_ENVS, 2) for a in action_table(2 * NUM_ENVS)]
    env.reset(seed=1)
    start = time.perf_counter()
    for k in range(VECTOR_STEPS):
        env.step(actions[k % 64])
    return VECTOR_STEPS * NUM_ENVS / (time.perf_counter() - start)


def cpp_rates(program: pathlib.Path) -> dict:
    out = subprocess.run(
        [program, "--benchmark_filter=^navigation/step/real_time$|^vector_env/navigation/envs:16/threads:[12]/spin:1000",
         "--benchmark_format=json", "--benchmark_repetitions=3", "--benchmark_min_time=0.3"],
        check=True, capture_output=True, text=True).stdout
    rates = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            rates[b["run_name"]] = b["items_per_second"]
    return rates


def main() -> None:
    out = pathlib.Path(sys.argv[1])
    program = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else
                           ROOT / "build" / "release" / "bench" / "vector_env_bench")
    made = gymnasium.make("rlnav/Navigation-v0")           # what a user gets: with wrappers
    raw = rlnav.RlnavEnv("navigation")                     # the env alone
    native1 = rlnav.RlnavVectorEnv("navigation", num_envs=NUM_ENVS, num_threads=1)
    native2 = rlnav.RlnavVectorEnv("navigation", num_envs=NUM_ENVS, num_threads=2)
    sync = SyncVectorEnv([rlnav.EnvFactory("navigation")] * NUM_ENVS)
    runs = {k: [] for k in ("cpp_single", "cpp1", "cpp2", "made", "raw", "native1", "native2",
                            "sync")}
    prefix = "vector_env/navigation/envs:16/threads:"
    for _ in range(ROUNDS):
        rates = cpp_rates(program)
        runs["cpp_single"].append(rates["navigation/step/real_time"])
        runs["cpp1"].append(rates[prefix + "1/spin:1000/real_time"])
        runs["cpp2"].append(rates[prefix + "2/spin:1000/real_time"])
        runs["made"].append(single_rate(made))
        runs["raw"].append(single_rate(raw))
        runs["native1"].append(vector_rate(native1))
        runs["native2"].append(vector_rate(native2))
        runs["sync"].append(vector_rate(sync))

    def ratio(a, b):  # median over the rounds of the rate ratio within each round
        return statistics.median(x / y for x, y in zip(runs[a], runs[b]))

    def rate(a):
        return statistics.median(runs[a])

    rows = [
        ("navigation step, C++ (vector_env_bench navigation/step)", rate("cpp_single"), 1.0),
        ("navigation step, Python gymnasium.make (wrappers)", rate("made"), ratio("made", "cpp_single")),
        ("navigation step, Python RlnavEnv", rate("raw"), ratio("raw", "cpp_single")),
        ("16 navigation envs 1 thread, C++ VectorEnv", rate("cpp1"), 1.0),
        ("16 navigation envs 1 thread, Python RlnavVectorEnv", rate("native1"), ratio("native1", "cpp1")),
        ("16 navigation envs 2 threads, C++ VectorEnv", rate("cpp2"), 1.0),
        ("16 navigation envs 2 threads, Python RlnavVectorEnv", rate("native2"), ratio("native2", "cpp2")),
        ("16 navigation envs, Python SyncVectorEnv over RlnavEnv", rate("sync"), ratio("sync", "cpp2")),
    ]
    native_over_sync = ratio("native2", "sync")
    tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    with open(tmp, "w", newline="") as f:
        f.write(f"# {time.strftime('%Y-%m-%dT%H:%M:%S%z')} load average {os.getloadavg()}\n")
        w = csv.writer(f)
        w.writerow(["what", "env_steps_per_second_median", "ratio_to_cpp_median"])
        for what, rate, ratio in rows:
            w.writerow([what, f"{rate:.0f}", f"{ratio:.3f}"])
        w.writerow(["native 2 threads / SyncVectorEnv", "", f"{native_over_sync:.2f}"])
    os.replace(tmp, out)
    for what, rate, ratio in rows:
        print(f"{what:60s} {rate:10.0f} steps/s  {ratio:.3f}x")
    print(f"native 2 threads / SyncVectorEnv: {native_over_sync:.2f}x")


if __name__ == "__main__":
    main()
