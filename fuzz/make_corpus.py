#!/usr/bin/env python3
"""Writes the seed corpora of fuzz/corpus/ from the shipped files (fuzz/README.md).

  fuzz/make_corpus.py [MAKE_SEEDS]   # MAKE_SEEDS: build/fuzz/fuzz/make_seeds (checkpoints, policies)

Seeds are kept small (at most a few tens of kilobytes) so that the mutations stay fast: long
shipped files (training logs, formation records) are cut to their first rows.
"""
import os
import random
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")


def out(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def shipped(path):
    with open(os.path.join(ROOT, path), "rb") as f:
        return f.read()


def scenarios():
    d = os.path.join(ROOT, "scenarios")
    for name in sorted(os.listdir(d)):
        if name.endswith(".yaml"):
            out("scenario_yaml_fuzz", name, shipped(os.path.join("scenarios", name)))
    for name in ("follower_deploy_limited.yaml", "follower_train_v1leader.yaml"):
        out("scenario_yaml_fuzz", "table_5_3_" + name,
            shipped(os.path.join("experiments", "table_5_3", name)))
    d = os.path.join(ROOT, "scenarios", "worlds")
    for name in sorted(os.listdir(d)):
        out("world_yaml_fuzz", name, shipped(os.path.join("scenarios", "worlds", name)))
    # A world with every obstacle shape and motion (docs/world_yaml.md).
    out("world_yaml_fuzz", "all_shapes.yaml", """physics: {control_dt: 0.05, substeps: 5}
workspace: {half_extent: [3, 4]}
sensor: {max_rows: 4, pad_distance: 5.0, range: 3.0, robots_as_obstacles: true}
robots:
  - {name: a, pose: [-2, -2, 0.5], radius: 0.12}
  - {name: b, pose: [2, 2, -1.5]}
obstacles:
  - {shape: circle, center: [0, 0], radius: 0.3, motion: static}
  - {shape: box, center: [1, -1], size: [0.4, 0.2], yaw: 0.3, motion: linear, velocity: [0.1, 0]}
  - {shape: circle, center: [-1, 1], radius: 0.2, motion: linear, velocity: [0, -0.2]}
""")


def alias_bomb(levels):
    """Anchors a, b, c, ... nested `levels` deep, each a list of ten aliases of the one before:
    10**levels nodes once expanded (docs/reliability.md, "Memory from small inputs")."""
    lines = ["a: &a [" + ", ".join(["lol"] * 10) + "]"]
    for i in range(1, levels):
        name, alias = chr(ord("a") + i), "*" + chr(ord("a") + i - 1)
        lines.append(f"{name}: &{name} [" + ", ".join([alias] * 10) + "]")
    return "\n".join(lines) + "\n"


def memory_bombs():
    # Small inputs that once took gigabytes or the stack: the alias bomb (7 levels, 1.8 GB
    # in `rlnav check`), one of 10 levels, and lists nested 1000 deep. They must be refused at
    # once; -rss_limit_mb (fuzz/CMakeLists.txt) fails the run if a mutation of them is not.
    for target, tail in (("scenario_yaml_fuzz", "env: navigation\n"),
                         ("world_yaml_fuzz", "robots: [{name: a, pose: [0, 0, 0]}]\n")):
        out(target, "alias_bomb_7_levels.yaml", alias_bomb(7) + tail)
        out(target, "alias_bomb_10_levels.yaml", alias_bomb(10) + tail)
        out(target, "nested_1000_deep.yaml", tail + "x: " + "[" * 1000 + "]" * 1000 + "\n")


def actions():
    # box_patrol.yaml's robots are a and b.
    rows = ["step,robot,a_force,a_torque"]
    rng = random.Random(1)
    for step in range(6):
        for robot in ("b", "a") if step % 2 else ("a", "b"):
            rows.append(f"{step},{robot},{rng.uniform(-1, 1):.3f},{rng.uniform(-1, 1):.3f}")
    out("actions_csv_fuzz", "six_steps.csv", "\n".join(rows) + "\n")
    out("actions_csv_fuzz", "columns_reordered_bom.csv",
        "\ufeffa_torque,robot,step,a_force\r\n0.5,a,0,1\r\n-0.5,b,0,-1\r\n0,a,1,1e-3\r\n0,b,1,2\r\n")
    out("actions_csv_fuzz", "quoted.csv", 'step,robot,a_force,a_torque\n0,"a",0.1,0.2\n0,"b",-1,1\n')


def starts():
    out("starts_fuzz", "table_5_1_starts.csv", shipped("experiments/table_5_1/starts.csv"))
    out("starts_fuzz", "leader_follower.csv",
        "# xL,yL,thetaL,xF,yF,thetaF\n-6,6,0,-7,6,0\n6, -6, 3.14, 5, -6, 3.14 # comment\n\n")
    out("starts_fuzz", "bom_crlf.csv", "\ufeff0.5,0.5,0\r\n-1,1,1.5\r\n")


def training_logs():
    for name in ("sac_fast", "td3_fast"):
        lines = shipped(f"experiments/table_5_1/runs/{name}/train_log.csv").decode().splitlines()
        out("training_log_fuzz", f"{name}_first_rows.csv", "\n".join(lines[:60]) + "\n")
    out("training_log_fuzz", "minimal.csv",
        "q0,eval_score,running_average,reward,episode\n0.5,,1,1,1\n0.25,3,2,3,2\n")


def records():
    def cut(directory, steps):
        ep = shipped(os.path.join(directory, "episode.csv")).decode().splitlines()
        header, row = ep[0], ep[1].split(",")
        cols = header.split(",")
        keep = lambda text: "\n".join(
            [text.splitlines()[0]] +
            [l for l in text.splitlines()[1:] if int(l.split(",", 1)[0]) < steps]) + "\n"
        robots = shipped(os.path.join(directory, "robots.csv")).decode()
        obstacles = shipped(os.path.join(directory, "obstacles.csv")).decode()
        if steps < int(row[cols.index("steps")]) + 1:
            row[cols.index("steps")] = str(steps - 1)
        return ("\n".join([header, ",".join(row)]) + "\n%%\n" + keep(robots) + "%%\n" +
                keep(obstacles))

    out("episode_record_fuzz", "navigation.txt",
        cut("experiments/table_5_1/eval/sac_fast_quiet/records/ep009", 10**9))
    out("episode_record_fuzz", "follower.txt",
        cut("experiments/table_5_3/eval/follower_sac/records/ep016", 40))
    out("episode_record_fuzz", "leader.txt",
        cut("experiments/table_5_2/eval/leader_sac_v1_ep1500/records/ep004", 40))
    out("episode_record_fuzz", "formation.txt",
        cut("experiments/table_5_5/eval/follower_sac_triangle_thesis/episodes/ep006", 12))


def models():
    out("rlnn_fuzz", "encoder.rlnn", shipped("models/encoder.rlnn"))


def steps():
    # Byte 0: env (0 navigation, 1 leader, 2 follower, 3 formation); byte 1: seed; then actions,
    # mostly within the action space (bytes < 224), some extremes (>= 224).
    rng = random.Random(7)
    for env in range(4):
        for k, extreme in enumerate((0.0, 0.05)):
            body = bytearray([env, rng.randrange(256)])
            for _ in range(300):
                body.append(rng.randrange(224, 256) if rng.random() < extreme
                            else rng.randrange(61, 163))
            out("step_fuzz", f"env{env}_{k}.bin", bytes(body))


def pngs():
    """Small PNGs built here from the format's definition (zlib, CRC-32): every colour type the
    reader takes, every filter type, a palette, an ancillary chunk and image data in two IDATs."""
    import struct
    import zlib

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    def png(w, h, color, rows, plte=None, split=False):
        data = zlib.compress(rows, 9)
        body = chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, color, 0, 0, 0))
        if plte:
            body += chunk(b"PLTE", plte)
        body += chunk(b"tEXt", b"k\x00v") if split else b""
        body += (chunk(b"IDAT", data[:3]) + chunk(b"IDAT", data[3:]) if split
                 else chunk(b"IDAT", data))
        return b"\x89PNG\r\n\x1a\n" + body + chunk(b"IEND", b"")

    out("png_fuzz", "rgb_3x2.png",
        png(3, 2, 2, b"\x00" + bytes(range(9)) + b"\x04" + bytes(range(9, 18))))
    out("png_fuzz", "palette_2x2.png",
        png(2, 2, 3, b"\x01\x00\x01\x02\x01\x00", plte=b"\xff\x00\x00\x00\xff\x00"))
    out("png_fuzz", "grey_alpha_2x1.png", png(2, 1, 4, b"\x03\x10\xff\x20\x80"))
    out("png_fuzz", "rgba_1x1.png", png(1, 1, 6, b"\x00\x01\x02\x03\x04"))
    out("png_fuzz", "grey_split_idat.png", png(1, 2, 0, b"\x00\x07\x00\x09", split=True))


def generated(make_seeds):
    for target in ("checkpoint_fuzz", "policy_fuzz"):
        os.makedirs(os.path.join(CORPUS, target), exist_ok=True)
    subprocess.run([make_seeds, os.path.join(CORPUS, "checkpoint_fuzz"),
                    os.path.join(CORPUS, "policy_fuzz")], check=True)


if __name__ == "__main__":
    for target in os.listdir(CORPUS) if os.path.isdir(CORPUS) else []:
        if target not in ("checkpoint_fuzz", "policy_fuzz") or len(sys.argv) > 1:
            shutil.rmtree(os.path.join(CORPUS, target))
    scenarios()
    memory_bombs()
    actions()
    starts()
    training_logs()
    records()
    models()
    steps()
    pngs()
    if len(sys.argv) > 1:
        generated(sys.argv[1])
