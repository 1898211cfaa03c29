"""Checks an installed rlnav wheel on a machine that has none of the libraries it was built from
(scripts/test-wheel.sh runs it; docs/python.md, "The wheel").

    python scripts/check_wheel.py --venv VENV --unrepaired WHEEL --tag manylinux_2_X [--no-hide]

1. The libraries to hide: every shared library that the ELF files of the unrepaired wheel (the
   extension and the bundled `rlnav`) resolve to here, except the manylinux policy's (auditwheel's
   own list for the repaired wheel's tag) and what those need.
2. Unless --no-hide, it re-runs itself in a private mount namespace (`unshare --mount`, root) with
   /dev/null bind-mounted over each of them, so that loading one fails ("file too short").
3. There: every ELF file of the installed package resolves (ldd) to the wheel's own copies
   (rlnav.libs) and the policy's libraries only; `rlnav run` writes its records and images, and
   `rlnav video` says the wheel has no video; then the Python suite runs against the installed
   package (tests/python, RLNAV_CLI the wheel's bundled `rlnav` executable).
Exits non-zero on the first failure, naming it.
"""

import argparse
import importlib.resources
import json
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import zipfile

ROOT = pathlib.Path(__file__).resolve().parents[1]


def fail(message: str) -> None:
    print(f"check_wheel: FAILED: {message}", file=sys.stderr)
    sys.exit(1)


def is_elf(path: pathlib.Path) -> bool:
    with open(path, "rb") as f:
        return f.read(4) == b"\x7fELF"


def ldd(path: pathlib.Path) -> dict:
    """soname -> resolved real path (None for 'not found'); the vDSO is left out."""
    out = subprocess.run(["ldd", str(path)], capture_output=True, text=True)
    if out.returncode != 0:
        fail(f"ldd {path}: {out.stderr.strip() or out.stdout.strip()}")
    libs = {}
    for line in out.stdout.splitlines():
        line = line.strip()
        m = re.match(r"(\S+) => not found", line)
        if m:
            libs[m.group(1)] = None
            continue
        m = re.match(r"(\S+) => (/\S+) \(0x", line)
        if m:
            libs[m.group(1)] = os.path.realpath(m.group(2))
            continue
        m = re.match(r"(/\S+) \(0x", line)  # the dynamic loader
        if m:
            libs[os.path.basename(m.group(1))] = os.path.realpath(m.group(1))
    return libs


def policy_libraries(tag: str) -> set:
    """The sonames the manylinux policy `tag` (e.g. manylinux_2_36) lets a wheel take from the
    system, as auditwheel lists them, plus the dynamic loader."""
    text = importlib.resources.files("auditwheel.policy").joinpath(
        "manylinux-policy.json").read_text()
    for policy in json.loads(text):
        if policy["name"] == tag:
            return set(policy["lib_whitelist"]) | {"ld-linux-x86-64.so.2"}
    fail(f"auditwheel has no policy {tag}")


def elf_files(directory: pathlib.Path) -> list:
    return sorted(p for p in directory.rglob("*") if p.is_file() and is_elf(p))


def site_packages(venv: pathlib.Path) -> pathlib.Path:
    out = subprocess.run([str(venv / "bin" / "python"), "-c",
                          "import rlnav, pathlib; print(pathlib.Path(rlnav.__file__).parents[1])"],
                         capture_output=True, text=True, cwd="/",
                         env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"})
    if out.returncode != 0:
        fail(f"import rlnav in {venv}: {out.stderr.strip()}")
    return pathlib.Path(out.stdout.strip()).resolve()  # ldd's paths are resolved too


def libraries_to_hide(unrepaired: pathlib.Path, allowed: set) -> list:
    with tempfile.TemporaryDirectory() as tmp:
        zipfile.ZipFile(unrepaired).extractall(tmp)
        linked = {}
        for elf in elf_files(pathlib.Path(tmp)):
            linked.update(ldd(elf))
    missing = sorted(name for name, path in linked.items() if path is None)
    if missing:
        fail(f"the unrepaired wheel's libraries are not all found here: {missing}")
    # What the allowed system libraries need stays visible too (libX11 needs libxcb, ...).
    keep = set()
    for name in allowed & set(linked):
        keep.add(linked[name])
        keep.update(p for p in ldd(pathlib.Path(linked[name])).values() if p)
    return sorted({path for name, path in linked.items() if path not in keep})


def check_inside(venv: pathlib.Path, allowed: set, hidden: list) -> None:
    for path in hidden:
        if os.path.getsize(path) != 0:
            fail(f"{path} is still visible")
    site = site_packages(venv)
    package_files = elf_files(site / "rlnav") + elf_files(site / "rlnav.libs")
    if not any(p.name.startswith("_rlnav") for p in package_files):
        fail(f"no extension in {site / 'rlnav'}")
    if not (site / "rlnav" / "bin" / "rlnav").is_file():
        fail("no bundled rlnav program")
    linked = {elf: ldd(elf) for elf in package_files}
    # What the policy's libraries need themselves is theirs to bring (libX11 needs libxcb, ...).
    theirs = set()
    for libs in linked.values():
        for name, path in libs.items():
            if name in allowed and path is not None:
                theirs.update(ldd(pathlib.Path(path)))
    system = set()
    for elf, libs in linked.items():
        for name, path in libs.items():
            if path is None:
                fail(f"{elf.relative_to(site)} needs {name}, which is not found")
            if path.startswith(str(site) + "/"):
                continue
            if name not in allowed and name not in theirs:
                fail(f"{elf.relative_to(site)} loads {name} from {path}: outside the wheel, not "
                     "in the manylinux policy and not needed by a library of it")
            system.add(name)
    print(f"check_wheel: {len(package_files)} ELF files resolve to the wheel and to "
          f"{', '.join(sorted(system & allowed))} of the policy (and "
          f"{', '.join(sorted(system - allowed)) or 'nothing'} that those need); "
          f"{len(hidden)} of this machine's libraries hidden")

    # The console script runs the bundled executable unless $RLNAV_CLI names another one.
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "RLNAV_CLI", "RLNAV_SCENARIO_DIR", "RLNAV_MODEL_DIR")}
    rlnav = venv / "bin" / "rlnav"
    with tempfile.TemporaryDirectory() as tmp:
        run = subprocess.run([str(rlnav), "run", "navigation", "--episodes", "2", "--out", "r"],
                             cwd=tmp, env=env, capture_output=True, text=True)
        if run.returncode != 0:
            fail(f"rlnav run navigation: exit {run.returncode}: {run.stderr.strip()}")
        for name in ("episodes/ep001/robots.csv", "trajectory.png", "metrics.json"):
            if not (pathlib.Path(tmp) / "r" / name).is_file():
                fail(f"rlnav run wrote no {name}")
        video = subprocess.run([str(rlnav), "video", "r", "--episodes", "0", "--out", "v.mp4"],
                               cwd=tmp, env=env, capture_output=True, text=True)
        if video.returncode == 0 or "RLNAV_VIDEO=OFF" not in video.stderr:
            fail(f"rlnav video: expected the no-video message, got exit {video.returncode}: "
                 f"{video.stderr.strip()}")
    print("check_wheel: rlnav run writes records and images; rlnav video names RLNAV_VIDEO=OFF")

    # The suite's C++/Python comparisons run the wheel's own executable.
    env["RLNAV_CLI"] = str(site / "rlnav" / "bin" / "rlnav")
    tests = subprocess.run([str(venv / "bin" / "python"), "-m", "pytest", "-q", "-p",
                            "no:cacheprovider", str(ROOT / "tests" / "python")],
                           cwd=ROOT, env=env)
    if tests.returncode != 0:
        fail(f"the Python suite against the installed wheel: exit {tests.returncode}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--venv", required=True, type=pathlib.Path)
    parser.add_argument("--unrepaired", required=True, type=pathlib.Path)
    parser.add_argument("--tag", required=True, help="the repaired wheel's policy, manylinux_2_X")
    parser.add_argument("--no-hide", action="store_true",
                        help="check without hiding the build's libraries (no namespace needed)")
    parser.add_argument("--inside", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--hidden", default="", help=argparse.SUPPRESS)
    args = parser.parse_args()
    allowed = policy_libraries(args.tag)
    if args.inside:
        hidden = [p for p in args.hidden.split(":") if p]
        for path in hidden:
            subprocess.run(["mount", "--bind", "/dev/null", path], check=True)
        check_inside(args.venv, allowed, hidden)
        return
    hidden = libraries_to_hide(args.unrepaired, allowed)
    print(f"check_wheel: hiding {len(hidden)} libraries, e.g. "
          f"{', '.join(os.path.basename(p) for p in hidden[:6])}")
    if args.no_hide:
        check_inside(args.venv, allowed, [])
        return
    probe = subprocess.run(["unshare", "--mount", "--propagation", "private", "true"],
                           capture_output=True, text=True)
    if probe.returncode != 0:
        fail("hiding the build's libraries needs a private mount namespace (unshare --mount, as "
             f"root): {probe.stderr.strip()}; --no-hide checks without hiding them")
    inner = [sys.executable, __file__, "--inside", "--venv", str(args.venv), "--unrepaired",
             str(args.unrepaired), "--tag", args.tag, "--hidden", ":".join(hidden)]
    sys.exit(subprocess.run(["unshare", "--mount", "--propagation", "private", "--"] + inner)
             .returncode)


if __name__ == "__main__":
    main()
