"""Step rates of rlnav's envs from Python against the C++ rates of the same run (issue 12 targets:
single env >= 0.5x C++; native vector env of 16 navigation envs >= 0.9x C++ VectorEnv and >= 5x
Gymnasium's SyncVectorEnv over the same envs), with 1 and with 2 threads.

Usage: env_step_bench.py OUT_CSV [--rounds N] [--seconds S] [--program VECTOR_ENV_BENCH]

Each round runs the C++ rows (VECTOR_ENV_BENCH, default build/release/bench/vector_env_bench:
navigation/step and vector_env/navigation/envs:16/threads:{1,2}/spin:1000, each for S seconds)
and then every Python pass (each stepping for at least S seconds), so that the shared machine's
load falls on C++ and Python alike; the ratios are taken within each round. The CSV has, per row,
the median, min and max over the rounds of the rate and of the ratio, and a breakdown of what a
vector step costs on top of C++ (the binding's step alone, without the Gymnasium wrapper, and the
caller's time outside the C++ step). The first lines are comments with the start time and
`uptime` at the start and the end.
"""

import argparse
import csv
import json
import os
import pathlib
import statistics
import subprocess
import time

import gymnasium
import numpy as np
from gymnasium.vector import SyncVectorEnv

import rlnav

NUM_ENVS = 16
ROOT = pathlib.Path(__file__).resolve().parents[2]
CPP_ROWS = {
    "cpp_single": "navigation/step/real_time",
    "cpp1": "vector_env/navigation/envs:16/threads:1/spin:1000/real_time",
    "cpp2": "vector_env/navigation/envs:16/threads:2/spin:1000/real_time",
}


def action_table(n):
    rng = np.random.default_rng(1)
    return [rng.uniform(-1, 1, size=n) for _ in range(64)]


def single_rate(env, seconds: float) -> float:
    """Steps of one env per second, resetting when an episode ends (as C++ navigation/step)."""
    actions = action_table(2)
    env.reset(seed=1)
    steps, chunk = 0, 2000
    start = time.perf_counter()
    while True:
        for k in range(chunk):
            _, _, terminated, truncated, _ = env.step(actions[k % 64])
            if terminated or truncated:
                env.reset()
        steps += chunk
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return steps / elapsed


def vector_rate(step, reset, seconds: float) -> float:
    """Env steps per second of a vector env's `step` (autoreset inside, as C++ VectorEnv)."""
    actions = [a.reshape(NUM_ENVS, 2) for a in action_table(2 * NUM_ENVS)]
    reset(1)
    batches, chunk = 0, 500
    start = time.perf_counter()
    while True:
        for k in range(chunk):
            step(actions[k % 64])
        batches += chunk
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return batches * NUM_ENVS / elapsed


def cpp_rates(program: pathlib.Path, seconds: float) -> dict:
    names = "|".join("^" + n.replace("/real_time", "") + "/real_time$" for n in CPP_ROWS.values())
    out = subprocess.run(
        [program, f"--benchmark_filter={names}", "--benchmark_format=json",
         f"--benchmark_min_time={seconds}"],
        check=True, capture_output=True, text=True).stdout
    rates = {b["name"]: b["items_per_second"] for b in json.loads(out)["benchmarks"]}
    return {key: rates[name] for key, name in CPP_ROWS.items()}


def uptime() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--seconds", type=float, default=1.0, help="length of every pass")
    parser.add_argument("--program", type=pathlib.Path,
                        default=ROOT / "build" / "release" / "bench" / "vector_env_bench")
    args = parser.parse_args()
    started = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    load_start = uptime()

    made = gymnasium.make("rlnav/Navigation-v0")           # what a user gets: with wrappers
    raw = rlnav.RlnavEnv("navigation")                     # the env alone
    native1 = rlnav.RlnavVectorEnv("navigation", num_envs=NUM_ENVS, num_threads=1)
    native2 = rlnav.RlnavVectorEnv("navigation", num_envs=NUM_ENVS, num_threads=2)
    # Without spinning the worker sleeps between steps: every step pays a futex wake-up.
    nospin2 = rlnav.RlnavVectorEnv("navigation", num_envs=NUM_ENVS, num_threads=2, spin_rounds=0)
    sync = SyncVectorEnv([rlnav.EnvFactory("navigation")] * NUM_ENVS)
    passes = {
        "made": lambda s: single_rate(made, s),
        "raw": lambda s: single_rate(raw, s),
        "native1": lambda s: vector_rate(native1.step, lambda x: native1.reset(seed=x), s),
        "native2": lambda s: vector_rate(native2.step, lambda x: native2.reset(seed=x), s),
        # The binding's step alone (no Gymnasium VectorEnv wrapper): what the wrapper costs.
        "core2": lambda s: vector_rate(native2._core.step, native2._core.reset, s),
        "nospin2": lambda s: vector_rate(nospin2.step, lambda x: nospin2.reset(seed=x), s),
        "sync": lambda s: vector_rate(sync.step, lambda x: sync.reset(seed=x), s),
    }
    runs = {k: [] for k in [*CPP_ROWS, *passes]}
    for r in range(args.rounds):
        for key, rate in cpp_rates(args.program, args.seconds).items():
            runs[key].append(rate)
        for key, run in passes.items():
            runs[key].append(run(args.seconds))
        print(f"round {r + 1}/{args.rounds}: " + ", ".join(
            f"{k} {v[-1]:.0f}" for k, v in runs.items()), flush=True)
    load_end = uptime()

    def ratios(a, b):  # per round: the rate ratio within the round
        return [x / y for x, y in zip(runs[a], runs[b])]

    def stats(values):
        return statistics.median(values), min(values), max(values)

    rows = [
        ("navigation step, C++ (vector_env_bench navigation/step)", "cpp_single", None),
        ("navigation step, Python gymnasium.make (wrappers)", "made", "cpp_single"),
        ("navigation step, Python RlnavEnv", "raw", "cpp_single"),
        ("16 navigation envs 1 thread, C++ VectorEnv", "cpp1", None),
        ("16 navigation envs 1 thread, Python RlnavVectorEnv", "native1", "cpp1"),
        ("16 navigation envs 2 threads, C++ VectorEnv", "cpp2", None),
        ("16 navigation envs 2 threads, Python RlnavVectorEnv", "native2", "cpp2"),
        ("16 navigation envs 2 threads, binding step alone (_rlnav.VectorEnv)", "core2", "cpp2"),
        ("16 navigation envs 2 threads, RlnavVectorEnv spin_rounds=0", "nospin2", "cpp2"),
        ("16 navigation envs, Python SyncVectorEnv over RlnavEnv", "sync", "cpp2"),
    ]
    table = []
    for what, key, base in rows:
        rate = stats(runs[key])
        ratio = stats(ratios(key, base)) if base else (1.0, 1.0, 1.0)
        table.append((what, *rate, *ratio))
    over_sync = stats(ratios("native2", "sync"))
    over_sync1 = stats(ratios("native1", "sync"))
    # What a 16-env batch costs the caller outside the C++ step (us): Python's batch time less
    # C++'s, per round.
    extra = {k: [1e6 * NUM_ENVS * (1 / p - 1 / c) for p, c in zip(runs[k], runs[base])]
             for k, base in (("native1", "cpp1"), ("native2", "cpp2"), ("core2", "cpp2"))}

    tmp = args.out.with_name(f".{args.out.name}.{os.getpid()}.tmp")
    with open(tmp, "w", newline="") as f:
        f.write(f"# started {started}; {args.rounds} rounds, {args.seconds} s per pass\n")
        f.write(f"# uptime at start: {load_start}\n# uptime at end:   {load_end}\n")
        w = csv.writer(f)
        w.writerow(["what", "steps_per_second_median", "steps_per_second_min",
                    "steps_per_second_max", "ratio_median", "ratio_min", "ratio_max"])
        for what, r_med, r_min, r_max, q_med, q_min, q_max in table:
            w.writerow([what, f"{r_med:.0f}", f"{r_min:.0f}", f"{r_max:.0f}",
                        f"{q_med:.3f}", f"{q_min:.3f}", f"{q_max:.3f}"])
        w.writerow(["RlnavVectorEnv 2 threads / SyncVectorEnv", "", "", "",
                    *(f"{x:.2f}" for x in over_sync)])
        w.writerow(["RlnavVectorEnv 1 thread / SyncVectorEnv", "", "", "",
                    *(f"{x:.2f}" for x in over_sync1)])
        for k, label in (("native1", "1 thread, RlnavVectorEnv"), ("native2", "2 threads, RlnavVectorEnv"),
                         ("core2", "2 threads, binding step alone")):
            med, lo, hi = stats(extra[k])
            w.writerow([f"us per 16-env batch on top of C++: {label}", "", "", "",
                        f"{med:.2f}", f"{lo:.2f}", f"{hi:.2f}"])
    os.replace(tmp, args.out)
    print(f"uptime at start: {load_start}\nuptime at end:   {load_end}")
    for what, r_med, r_min, r_max, q_med, q_min, q_max in table:
        print(f"{what:70s} {r_med:9.0f} [{r_min:.0f}, {r_max:.0f}] steps/s  "
              f"{q_med:.3f}x [{q_min:.3f}, {q_max:.3f}]")
    print(f"RlnavVectorEnv 2 threads / SyncVectorEnv: {over_sync[0]:.2f}x "
          f"[{over_sync[1]:.2f}, {over_sync[2]:.2f}]")
    for k in extra:
        med, lo, hi = stats(extra[k])
        print(f"us per batch on top of C++, {k}: {med:.2f} [{lo:.2f}, {hi:.2f}]")


if __name__ == "__main__":
    main()
