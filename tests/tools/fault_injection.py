#!/usr/bin/env python3
"""Fault injection for the rlnav command line (issue 14; docs/reliability.md).

SIGKILL: `rlnav train`, `rlnav encoder train`, `rlnav run` and `rlnav eval` are killed at random
moments, TRIES times each. After every kill each file left in the output is either absent or
complete and valid (a record directory whole and equal to the uninterrupted run's, a CSV a prefix of
its rows, an archive with its magic and CRC-32, JSON that parses, a PNG up to its IEND chunk); only
temporaries of the killed writer (.NAME.PID.N.tmp) may be left besides, and the next command removes
them. Resuming (train --resume from the checkpoint left, or the same command again with --force)
gives exactly the files of an uninterrupted run (wall-clock fields aside).

Disk full: every writer (train, encoder dataset|train, run, eval, rollout, plot, video, metrics)
writes into a small tmpfs this script mounts, filled so that the write fails part-way: the command
fails with exit 1 and "No space left on device", leaves no partial file under a final name, and an
earlier file of the same name is kept as it was. Skipped, saying why, where mounting is not allowed.

  fault_injection.py --rlnav BUILD/tools/rlnav [--tries 50] [--seed 1] [--only kill|disk]
                     [--commands train,encoder,run,eval] [--work DIR]

Exit 0 if every check held, 1 otherwise; prints one summary line per command.
"""
import argparse
import csv
import io
import json
import os
import random
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TEMPORARY = re.compile(r"^\..+\.\d+\.\d+\.tmp$")
# Columns and keys that hold wall-clock time, not results.
WALL_COLUMNS = {"wall_time", "seconds"}
WALL_KEY = re.compile(r"wall|elapsed|seconds|time_s|load_average")
# Checkpoint entries (arrays of doubles) holding wall-clock seconds: entry -> (record length,
# indices within a record), as agents/src/trainer.cpp SaveCheckpoint lays them out.
WALL_DOUBLES = {"trainer/log": (10, {9}), "trainer/episode": (12, {8, 11})}


class Failure(Exception):
    pass


def run(cmd, cwd, timeout=900, check=True):
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                       timeout=timeout)
    if check and p.returncode != 0:
        raise Failure(f"{' '.join(cmd)} exited {p.returncode}: {p.stderr.strip()[-600:]}")
    return p


# --- validity of what a killed command left ------------------------------------------------

def csv_rows(path):
    with open(path, newline="") as f:
        text = f.read()
    if text and not text.endswith("\n"):
        raise Failure(f"{path}: does not end with a newline (cut off)")
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise Failure(f"{path}: empty")
    width = len(rows[0])
    for i, r in enumerate(rows):
        if len(r) != width:
            raise Failure(f"{path}:{i + 1}: {len(r)} fields, the header has {width}")
    return rows


def without_wall(rows):
    keep = [i for i, c in enumerate(rows[0]) if c not in WALL_COLUMNS]
    return [[r[i] for i in keep] for r in rows]


def check_crc_trailer(path, magic):
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(magic):
        raise Failure(f"{path}: bad magic")
    if len(data) < len(magic) + 4:
        raise Failure(f"{path}: truncated")
    (crc,) = struct.unpack("<I", data[-4:])
    if zlib.crc32(data[:-4]) & 0xFFFFFFFF != crc:
        raise Failure(f"{path}: CRC-32 mismatch (a partial or corrupted file)")


def archive_entries(path):
    """The named entries of an rlnav archive (io/archive.h layout), CRC checked."""
    check_crc_trailer(path, b"RLNAVCKP")
    with open(path, "rb") as f:
        data = f.read()
    pos = 8
    _, count = struct.unpack_from("<II", data, pos)
    pos += 8
    entries = {}
    for _ in range(count):
        (n,) = struct.unpack_from("<I", data, pos)
        key = data[pos + 4:pos + 4 + n].decode()
        pos += 4 + n
        (m,) = struct.unpack_from("<Q", data, pos)
        entries[key] = data[pos + 8:pos + 8 + m]
        pos += 8 + m
    if pos != len(data) - 4:
        raise Failure(f"{path}: entries do not end at the CRC")
    return entries


def check_png(path):
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(b"\x89PNG\r\n\x1a\n") or not data.endswith(b"IEND\xaeB`\x82"):
        raise Failure(f"{path}: not a whole PNG")


def check_whole(path):
    """A file of a known kind is complete; a kind this script cannot check is a failure."""
    if path.endswith(".csv"):
        csv_rows(path)
    elif path.endswith(".json"):
        with open(path) as f:
            json.load(f)
    elif path.endswith(".png"):
        check_png(path)
    elif path.endswith((".rlckpt", ".policy")):
        check_crc_trailer(path, b"RLNAVCKP")
    elif path.endswith(".rlnn"):
        check_crc_trailer(path, b"RLNAVNN\0")
    elif path.endswith((".yaml", ".md")):
        with open(path, "rb") as f:
            if not f.read().endswith(b"\n"):
                raise Failure(f"{path}: does not end with a newline (cut off)")
    else:
        raise Failure(f"{path}: written, and not a kind whose wholeness can be checked")


def strip_wall_json(value):
    if isinstance(value, dict):
        return {k: strip_wall_json(v) for k, v in value.items() if not WALL_KEY.search(k)}
    if isinstance(value, list):
        return [strip_wall_json(v) for v in value]
    return value


def files_under(top):
    """Relative paths of every file and directory under top, temporaries listed apart."""
    files, temporaries = [], []
    for dirpath, dirnames, filenames in os.walk(top):
        for name in list(dirnames):
            if TEMPORARY.match(name):
                temporaries.append(os.path.relpath(os.path.join(dirpath, name), top))
                dirnames.remove(name)
        for name in filenames:
            rel = os.path.relpath(os.path.join(dirpath, name), top)
            (temporaries if TEMPORARY.match(name) else files).append(rel)
    return sorted(files), sorted(temporaries)


def check_left(out, ref):
    """Every final-named file under `out` is complete and valid against the reference `ref`."""
    files, temporaries = files_under(out)
    for rel in files:
        path, ref_path = os.path.join(out, rel), os.path.join(ref, rel)
        name = os.path.basename(rel)
        if not os.path.exists(ref_path):
            raise Failure(f"{rel}: not a file the uninterrupted run writes")
        if name.endswith(".rlckpt"):
            check_crc_trailer(path, b"RLNAVCKP")
        elif name.endswith(".policy"):
            check_crc_trailer(path, b"RLNAVCKP")
        elif name.endswith(".rlnn"):
            check_crc_trailer(path, b"RLNAVNN\0")
            same(path, ref_path)
        elif name.endswith(".csv"):
            rows, ref_rows = without_wall(csv_rows(path)), without_wall(csv_rows(ref_path))
            if rows != ref_rows[:len(rows)]:
                raise Failure(f"{rel}: its rows are not a prefix of the uninterrupted run's")
        elif name.endswith(".json"):
            with open(path) as f:
                json.load(f)
        elif name.endswith(".png"):
            check_png(path)
        else:
            same(path, ref_path)
    # A record directory exists only whole: the three files, equal to the uninterrupted run's.
    for dirpath, dirnames, _ in os.walk(out):
        for d in dirnames:
            if re.fullmatch(r"ep\d+", d):
                rec = os.path.join(dirpath, d)
                rel = os.path.relpath(rec, out)
                for f in ("episode.csv", "robots.csv", "obstacles.csv"):
                    if not os.path.exists(os.path.join(rec, f)):
                        raise Failure(f"{rel}: a record directory without {f}")
                    same(os.path.join(rec, f), os.path.join(ref, rel, f))
    return len(files), len(temporaries)


def same(path, ref_path):
    with open(path, "rb") as a, open(ref_path, "rb") as b:
        if a.read() != b.read():
            raise Failure(f"{path}: differs from the uninterrupted run's {ref_path}")


def compare_final(out, ref, ignore=()):
    """`out` holds exactly the files of `ref`, equal (wall-clock fields aside)."""
    files, temporaries = files_under(out)
    ref_files, _ = files_under(ref)
    if temporaries:
        raise Failure(f"temporaries left after the resumed run: {temporaries}")
    files = [f for f in files if f not in ignore]
    ref_files = [f for f in ref_files if f not in ignore]
    if files != ref_files:
        raise Failure(f"files differ from the uninterrupted run: {sorted(set(files) ^ set(ref_files))}")
    for rel in files:
        path, ref_path = os.path.join(out, rel), os.path.join(ref, rel)
        if rel.endswith(".rlckpt"):
            a, b = archive_entries(path), archive_entries(ref_path)
            for entries in (a, b):
                for key, (length, wall) in WALL_DOUBLES.items():
                    raw = entries.get(key, b"")
                    if len(raw) % (8 * length) != 0:
                        raise Failure(f"{rel}: {key} is not records of {length} doubles; "
                                      "update WALL_DOUBLES to the trainer's checkpoint layout")
                    entries[key] = [v for i, v in enumerate(struct.iter_unpack("<Q", raw))
                                    if i % length not in wall]
            if a != b:
                diff = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
                raise Failure(f"{rel}: entries {diff[:8]} differ from the uninterrupted run's")
        elif rel.endswith(".csv"):
            if without_wall(csv_rows(path)) != without_wall(csv_rows(ref_path)):
                raise Failure(f"{rel}: differs from the uninterrupted run's")
        elif rel.endswith(".json"):
            with open(path) as a, open(ref_path) as b:
                x, y = json.load(a), json.load(b)
            text = lambda v: json.dumps(strip_wall_json(v), sort_keys=True).replace(out, "OUT")
            if text(x) != text(y).replace(ref, "OUT"):
                raise Failure(f"{rel}: differs from the uninterrupted run's")
        elif rel.endswith(".md"):
            continue  # holds the run directory's name
        else:
            same(path, ref_path)


# --- the commands ----------------------------------------------------------------------------

class Command:
    """One command of the kill experiment: how to start it into OUT and how to finish it."""

    def __init__(self, name, argv, resume, ignore=()):
        self.name, self.argv, self.resume, self.ignore = name, argv, resume, ignore


def commands(rlnav, work):
    dataset = os.path.join(work, "encoder_data.csv")
    run([rlnav, "encoder", "dataset", "--samples", "3000", "--seed", "5", "--out", dataset], work)
    policy = os.path.join(ROOT, "models", "navigation_sac.policy")
    train = [rlnav, "train", "navigation", "--algo", "sac", "--seed", "3", "--max-episodes", "4",
             "--batch", "64", "--checkpoint-every", "1", "--quiet", "--out", "{out}"]

    def train_resume(out):
        ck = os.path.join(out, "checkpoint.rlckpt")
        if os.path.exists(ck):
            return [a.format(out=out) for a in train] + ["--resume", ck]
        return [a.format(out=out) for a in train] + ["--force"]

    encoder = [rlnav, "encoder", "train", "--data", dataset, "--epochs", "6", "--seed", "5",
               "--out", "{out}/encoder.rlnn", "--log", "{out}/encoder_log.csv"]
    run_cmd = [rlnav, "run", "navigation", "--policy", "apf", "--episodes", "8", "--out", "{out}"]
    eval_cmd = [rlnav, "eval", "navigation", "--policy", policy, "--episodes", "8", "--out", "{out}"]
    again = lambda argv, extra: (lambda out: [a.format(out=out) for a in argv] + extra)
    return {
        "train": Command("train", train, train_resume),
        "encoder": Command("encoder train", encoder, again(encoder, [])),
        "run": Command("run", run_cmd, again(run_cmd, ["--force"])),
        "eval": Command("eval", eval_cmd, again(eval_cmd, ["--force"])),
    }


def kill_experiment(cmd, work, tries, rng):
    ref = os.path.join(work, "ref-" + cmd.name.replace(" ", "_"))
    os.makedirs(ref)
    t0 = time.monotonic()
    run([a.format(out=ref) for a in cmd.argv], work)
    duration = time.monotonic() - t0
    killed_running = files_seen = temporaries_seen = 0
    for k in range(tries):
        out = os.path.join(work, f"kill-{cmd.name.replace(' ', '_')}-{k}")
        os.makedirs(out)
        p = subprocess.Popen([a.format(out=out) for a in cmd.argv], cwd=work,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.0, 1.1 * duration))
        if p.poll() is None:
            killed_running += 1
        p.send_signal(signal.SIGKILL)
        p.wait()
        try:
            n, t = check_left(out, ref)
            files_seen += n
            temporaries_seen += t
            run(cmd.resume(out), work)
            compare_final(out, ref, cmd.ignore)
        except Failure as e:
            raise Failure(f"{cmd.name}, try {k + 1}: {e}") from None
        shutil.rmtree(out)
    print(f"kill {cmd.name:13s}: {tries} tries, {killed_running} killed while running "
          f"(uninterrupted run {duration:.1f} s), {files_seen} files and {temporaries_seen} "
          f"temporaries left were checked, every resume equal to the uninterrupted run")
    return killed_running


# --- disk full -------------------------------------------------------------------------------

def mount_tmpfs(path, size_kib):
    os.makedirs(path, exist_ok=True)
    p = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size_kib}k", "tmpfs", path],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        return p.stderr.strip() or f"mount exited {p.returncode}"
    return None


def free_bytes(path):
    s = os.statvfs(path)
    return s.f_bavail * s.f_frsize


def fill(path, leave):
    """Fills the file system of `path` so that about `leave` bytes stay free."""
    filler = os.path.join(path, "filler")
    with open(filler, "ab") as f:
        while free_bytes(path) > leave + 4096:
            f.write(b"\0" * min(65536, free_bytes(path) - leave))
            f.flush()
            os.fsync(f.fileno())
    return filler


def disk_full_experiment(rlnav, work, rng):
    mnt = os.path.join(work, "full")
    reason = mount_tmpfs(mnt, 64)
    if reason is not None:
        print(f"disk full: SKIPPED: cannot mount a tmpfs here ({reason}); run as root")
        return 0
    subprocess.run(["umount", mnt], check=True)
    src = os.path.join(work, "disk-src")
    os.makedirs(src)
    record = os.path.join(src, "rec")
    run([rlnav, "run", "navigation", "--policy", "apf", "--episodes", "1", "--no-images",
         "--out", record], work)
    record = os.path.join(record, "episodes", "ep000")
    log = os.path.join(ROOT, "experiments", "table_5_1", "runs", "sac_fast", "train_log.csv")
    data = os.path.join(src, "data.csv")
    run([rlnav, "encoder", "dataset", "--samples", "1500", "--seed", "5", "--out", data], work)
    world = os.path.join(ROOT, "scenarios", "worlds", "box_patrol.yaml")
    actions = os.path.join(src, "actions.csv")
    with open(actions, "w") as f:
        f.write("step,robot,a_force,a_torque\n")
        for s in range(200):
            f.write(f"{s},a,0.5,0.1\n{s},b,-0.5,0.2\n")
    # name -> (argv with {d} for the tmpfs directory, the files it writes there)
    writers = {
        "encoder dataset": ([rlnav, "encoder", "dataset", "--samples", "20000", "--seed", "5",
                             "--out", "{d}/data.csv"], ["data.csv"]),
        "encoder train": ([rlnav, "encoder", "train", "--data", data, "--epochs", "1",
                           "--out", "{d}/enc.rlnn", "--log", "{d}/log.csv"],
                          ["enc.rlnn", "log.csv"]),
        "rollout": ([rlnav, "rollout", "--world", world, "--actions", actions, "--sensor",
                     "--out", "{d}/traj.csv"], ["traj.csv"]),
        "plot": ([rlnav, "plot", "training", log, "--out", "{d}/p.png"], ["p.png"]),
        "video": ([rlnav, "video", record, "--out", "{d}/v.avi"], ["v.avi"]),
        "metrics": ([rlnav, "metrics", record, "--out", "{d}/m.json", "--markdown", "{d}/m.md"],
                    ["m.json", "m.md"]),
        "train --model": ([rlnav, "train", "navigation", "--algo", "sac", "--max-episodes", "1",
                           "--quiet", "--out", "{d}/t", "--model", "{d}/model.policy"],
                          ["model.policy"]),
        "train": ([rlnav, "train", "navigation", "--algo", "sac", "--max-episodes", "2",
                   "--quiet", "--out", "{d}/t"], []),
        "run": ([rlnav, "run", "navigation", "--policy", "apf", "--episodes", "3", "--out",
                 "{d}/r"], []),
        "eval": ([rlnav, "eval", "navigation", "--policy", "go-to-goal", "--episodes", "3",
                  "--out", "{d}/e"], []),
    }
    checked = 0
    for name, (argv, outputs) in writers.items():
        # The size the writer needs: what it writes into a roomy tmpfs.
        if mount_tmpfs(mnt, 262144) is not None:
            raise Failure("cannot mount the tmpfs a second time")
        try:
            run([a.format(d=mnt) for a in argv], work)
            need = sum(os.path.getsize(os.path.join(dp, f))
                       for dp, _, fs in os.walk(mnt) for f in fs)
        finally:
            subprocess.run(["umount", mnt], check=True)
        for fraction in (0.0, 0.3, 0.8):
            if mount_tmpfs(mnt, max(256, 2 * need // 1024 + 512)) is not None:
                raise Failure("cannot mount the tmpfs")
            try:
                # Earlier files under the final names (and an unrelated one) must survive.
                earlier = {}
                for o in outputs + ["unrelated.txt"]:
                    content = f"earlier {o} {rng.random()}\n".encode()
                    with open(os.path.join(mnt, o), "wb") as f:
                        f.write(content)
                    earlier[o] = content
                fill(mnt, int(fraction * need))
                p = run([a.format(d=mnt) for a in argv], work, check=False)
                where = f"disk full, {name}, {int(fraction * need)} of {need} bytes free"
                if p.returncode != 1:
                    raise Failure(f"{where}: exit {p.returncode}, expected 1; stderr: {p.stderr[-400:]}")
                if "No space left on device" not in p.stderr:
                    raise Failure(f"{where}: the error does not give the reason: {p.stderr[-400:]}")
                # Each output holds its earlier content, or is a new file complete and valid
                # (a command that writes several files may have written some before the disk
                # filled up); any other file is whole.
                files, temporaries = files_under(mnt)
                if temporaries:
                    raise Failure(f"{where}: temporaries left: {temporaries}")
                for rel in files:
                    path = os.path.join(mnt, rel)
                    if rel == "filler":
                        continue
                    if rel in earlier:
                        with open(path, "rb") as f:
                            if f.read() == earlier[rel]:
                                continue
                        if rel == "unrelated.txt":
                            raise Failure(f"{where}: an unrelated earlier file was changed")
                    try:
                        check_whole(path)
                    except Failure as e:
                        raise Failure(f"{where}: {e}") from None
                checked += 1
            finally:
                subprocess.run(["umount", mnt], check=True)
        print(f"disk full {name:15s}: needs {need} bytes; with 0, 30 and 80 % of it free: exit 1, "
              f"'No space left on device', earlier files kept or replaced whole, nothing partial left")
    return checked


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rlnav", required=True)
    ap.add_argument("--tries", type=int, default=50)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--only", choices=("kill", "disk"))
    ap.add_argument("--commands", default="train,encoder,run,eval")
    ap.add_argument("--work", help="scratch directory (default: a new one in $TMPDIR, removed)")
    args = ap.parse_args()
    rlnav = os.path.abspath(args.rlnav)
    rng = random.Random(args.seed)
    work = args.work or tempfile.mkdtemp(prefix="rlnav-fault-")
    os.makedirs(work, exist_ok=True)
    try:
        if args.only != "disk":
            cmds = commands(rlnav, work)
            for key in args.commands.split(","):
                kill_experiment(cmds[key], work, args.tries, rng)
        if args.only != "kill":
            disk_full_experiment(rlnav, work, rng)
    except (Failure, subprocess.TimeoutExpired) as e:
        print(f"FAILED: {e}", file=sys.stderr)
        return 1
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)
    print("fault injection: every check held")
    return 0


if __name__ == "__main__":
    sys.exit(main())
