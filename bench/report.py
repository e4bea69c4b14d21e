#!/usr/bin/env python3
"""Run the benchmarks and write docs/results.md: every figure they print, the machine they ran on and
the date, the seed's figure beside each where there is one.

Each benchmark prints ``name: value`` lines, its headline last; this script runs them one after the
other (as ``make bench`` does), keeps what they print, and writes one section per benchmark. With
``--only NAME ...`` only those run and the other sections of the existing page are kept as they
were (each section says when and on what it ran). A section may run another one's script with
other arguments (``SCRIPTS``: ``rest_hold_live`` is ``rest_hold.py --live``). Each run's whole
output, its progress and per-run lines on stderr included, is kept in ``out/bench/<section>.log``.

Each section also records a hash of what its figures depend on (:func:`inputs_of`: the benchmark
script, every suite module it imports or starts as a node, transitively, and the config files it
names, with the ones those name). ``--stale`` runs nothing: it lists the sections whose inputs
changed since they ran (or that carry no hash) and exits 1 if there is one.

    python bench/report.py [--only stop_damping calibration] [--out docs/results.md]
    python bench/report.py --stale
"""
from __future__ import annotations

import argparse
import ast
import hashlib
import os
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

BENCH = Path(__file__).resolve().parent
REPO = BENCH.parent
LOGS = REPO / "out" / "bench"     # each run's full output (the page keeps only the figures)
LINE = re.compile(r"^([A-Za-z_][\w.\-]*): (\S.*)$")

# script, arguments, the seed's figures (figure name -> what the seed reports, where)
BENCHMARKS = [
    ("controller_step", [], {}),
    ("valve_test", [], {}),
    ("calibration", [], {}),
    ("robust_tuning", [], {}),
    ("live_fine_tuning", [], {}),
    ("live_bayes_tuning", [], {}),
    ("commissioning", [], {}),
    ("es_convergence", [], {"iterations_to_5pct": "about 1000 iterations to converge (Fig. 30)"}),
    ("schedule_quality", [], {}),
    ("stop_damping", [], {"stop_reduction_pct_crane_rest_after_raise": "about 30 % on the sudden stop after a raise (7.4, test condition 2)"}),
    ("rest_hold", [], {}),
    ("rest_hold_live", ["--live"], {}),
    ("seed_conditions", [], {"condition_1_raise_step_J_reduction_pct": "about 30 % (7.4, test condition 1)",
                             "condition_2_stop_after_raise_overshoot_reduction_pct": "about 30 % (7.4, test condition 2)",
                             "condition_2_stop_after_raise_settling_reduction_pct": "about 30 % (7.4, test condition 2)",
                             "condition_3_raise_telescope_extended_J_reduction_pct": "about 30 % (7.4, test condition 3)",
                             "seed_conditions_min_pct": "about 30 % (7.4)"}),
    ("wheel_loader_ride", [], {"cab_reduction_pressure_fb_pct": "17.3 % (10.3, pressure feedback, cab)",
                               "cab_reduction_accel_fb_pct": "38.6 % (10.3, acceleration feedback, cab)"}),
    ("sim_speed", [], {}),
    ("estimator_step", [], {}),
    ("can_bridge_rate", ["--seconds", "20"], {}),
    ("plant_node_rate", ["--seconds", "60"], {}),
    ("loop_latency", ["--seconds", "60"], {}),
    ("record_throughput", ["--seconds", "120"], {}),
    ("crane_feedback", [], {}),
    ("crane_configurations", [], {"energy_saving_4_vs_1_pct": "42.7 % (7.4, Fig. 56-57)"}),
    ("fault_matrix", [], {}),
]
# a section that runs another section's script with other arguments: section -> script
SCRIPTS = {"rest_hold_live": "rest_hold"}


def script_of(name: str) -> Path:
    return BENCH / f"{SCRIPTS.get(name, name)}.py"


SRC = REPO / "src"
CONFIG = REPO / "config"
MODULE_NAME = re.compile(r"\bhydrodamp_[a-z_]+(?:\.[a-z_]+)+\b")


def _module_path(name: str) -> Path | None:
    """The source file of a suite module (``hydrodamp_x.y``) or a bench helper (``node_procs``)."""
    parts = name.split(".")
    if parts[0].startswith("hydrodamp_"):
        base = SRC / parts[0] / parts[0]
        for cand in (base.joinpath(*parts[1:]).with_suffix(".py"), base.joinpath(*parts[1:], "__init__.py")):
            if cand.is_file():
                return cand
        return None
    cand = BENCH / f"{name}.py"
    return cand if len(parts) == 1 and cand.is_file() else None


def _module_of(path: Path) -> str:
    if path.parent == BENCH:
        return path.stem
    rel = path.relative_to(SRC).parts[1:]
    return ".".join(rel).removesuffix(".py").removesuffix(".__init__")


def _references(path: Path) -> tuple[set[str], set[str]]:
    """(modules imported or named, string constants) of one Python file."""
    tree = ast.parse(path.read_text())
    mods, strings = set(), set()
    here = _module_of(path).split(".")
    for n in ast.walk(tree):
        if isinstance(n, ast.Import):
            mods |= {a.name for a in n.names}
        elif isinstance(n, ast.ImportFrom):
            base = n.module or ""
            if n.level:
                pkg = here[:-n.level] if path.name != "__init__.py" else here[:len(here) - n.level + 1]
                base = ".".join(pkg + ([base] if base else []))
            mods.add(base)
            mods |= {f"{base}.{a.name}" for a in n.names}
        elif isinstance(n, ast.Constant) and isinstance(n.value, str):
            strings.add(n.value)
            mods |= set(MODULE_NAME.findall(n.value))
    return mods, strings


def inputs_of(name: str) -> list[Path]:
    """What a benchmark's figures depend on: its script, the suite's modules it imports or names (a
    node it starts with ``-m``), transitively, and the config files the script names by stem, with
    the config files and node modules those name in turn."""
    stems: dict[str, list[Path]] = {}
    for p in sorted(CONFIG.iterdir()):
        if p.is_file():
            stems.setdefault(p.stem, []).append(p)       # crane.yaml and crane.dbc
    script = script_of(name)
    words = {w for text in _references(script)[1] for w in re.findall(r"[A-Za-z_]\w*", text)}
    todo = [script] + [f for w in words for f in stems.get(w, [])]
    seen: set[Path] = set()
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        if f.suffix == ".py":
            named = _references(f)[0]
        else:                        # a config file: the config files and node modules it names
            text = f.read_text(errors="replace")
            todo += [g for w in set(re.findall(r"[A-Za-z_]\w*", text)) for g in stems.get(w, [])]
            named = set(MODULE_NAME.findall(text))
        todo += [q for q in map(_module_path, named) if q is not None]
    return sorted(seen)


def inputs_hash(name: str) -> str:
    h = hashlib.sha256()
    for f in inputs_of(name):
        h.update(str(f.relative_to(REPO)).encode() + b"\0" + hashlib.sha256(f.read_bytes()).digest())
    return h.hexdigest()[:16]


def machine_text() -> str:
    cpu = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = ""
    try:
        kb = int(next(x for x in Path("/proc/meminfo").read_text().splitlines() if x.startswith("MemTotal")).split()[1])
        mem = f", {kb / 2**20:.0f} GiB"
    except (OSError, StopIteration, ValueError):
        pass
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=REPO).stdout.strip()
    except OSError:
        commit = "?"
    return (f"{cpu or platform.processor()}, {os.cpu_count()} cores{mem}; {platform.system()} {platform.release()}; "
            f"Python {platform.python_version()}; commit {commit}")


def first_line(script: Path) -> str:
    text = script.read_text()
    m = re.search(r'"""(.*?)(\n\n|""")', text, re.S)
    return " ".join(m.group(1).split()) if m else ""


def run(name: str, args: list[str], seed: dict[str, str], logs: Path = LOGS) -> str:
    """One benchmark's section; what it printed, stderr too, is kept in ``logs/<name>.log`` (a live
    run's per-graph lines are what tells a lost stream from a stop that rang)."""
    script = script_of(name)
    t0 = time.monotonic()
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE=os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST"))
    print(f"[{time.strftime('%H:%M:%S')}] {name} {' '.join(args)}", file=sys.stderr, flush=True)
    r = subprocess.run([sys.executable, str(script), *args], capture_output=True, text=True, cwd=REPO, env=env)
    took = time.monotonic() - t0
    logs.mkdir(parents=True, exist_ok=True)
    (logs / f"{name}.log").write_text(f"$ python bench/{script.name}{' ' + ' '.join(args) if args else ''}\n"
                                      f"# exit {r.returncode}, {took:.0f} s\n## stdout\n{r.stdout}## stderr\n{r.stderr}")
    figures = [(m.group(1), m.group(2)) for m in map(LINE.match, r.stdout.splitlines()) if m]
    head = [f"<!-- bench: {name} -->", f"<!-- inputs: {inputs_hash(name)} ({len(inputs_of(name))} files) -->",
            f"## {name}", "", first_line(script), "",
            f"`python bench/{script.name}{' ' + ' '.join(args) if args else ''}`: {time.strftime('%Y-%m-%d %H:%M')}, "
            f"{took:.0f} s, on {machine_text()}.", ""]
    if r.returncode != 0 or not figures:
        tail = (r.stderr or r.stdout)[-1500:]
        return "\n".join(head + [f"**Failed** (exit {r.returncode}):", "", "```text", tail.strip(), "```", "", "<!-- end -->", ""])
    rows = ["| figure | value | the seed |", "|---|---|---|"]
    for i, (k, v) in enumerate(figures):
        name_cell = f"**{k}** (headline)" if i == len(figures) - 1 else k
        rows.append(f"| {name_cell} | {v} | {seed.get(k, '')} |")
    return "\n".join(head + rows + ["", "<!-- end -->", ""])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", nargs="*", default=None, help="benchmarks to run (default: all)")
    ap.add_argument("--out", default=str(REPO / "docs" / "results.md"))
    ap.add_argument("--stale", action="store_true",
                    help="run nothing: list the sections whose inputs changed since they ran; exit 1 if any")
    args = ap.parse_args()
    names = [b[0] for b in BENCHMARKS]
    if args.stale:
        raise SystemExit(stale(Path(args.out), names))
    for n in args.only or []:
        if n not in names:
            raise SystemExit(f"--only: {n}: not one of {', '.join(names)}")
    out = Path(args.out)
    old = out.read_text() if out.exists() else ""
    kept = {m.group(1): m.group(0) for m in re.finditer(r"<!-- bench: (\w+) -->.*?<!-- end -->\n", old, re.S)}
    sections = []
    for name, bargs, seed in BENCHMARKS:
        if args.only is None or name in args.only:
            kept[name] = run(name, bargs, seed)
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(page([kept.get(n, "") for n in names]))     # after each one: nothing lost
        sections.append(kept.get(name, ""))
    out.write_text(page(sections))
    print(f"wrote {out}", file=sys.stderr)


def stale(out: Path, names: list[str]) -> int:
    """Print every section whose recorded inputs hash differs from the tree's (or is missing)."""
    text = out.read_text() if out.exists() else ""
    recorded = dict(re.findall(r"<!-- bench: (\w+) -->\n<!-- inputs: (\w+)", text))
    bad = []
    for n in names:
        now = inputs_hash(n)
        if n not in recorded:
            bad.append(f"{n}: no inputs hash recorded (ran before hashes were kept, or never)")
        elif recorded[n] != now:
            bad.append(f"{n}: inputs changed since it ran ({recorded[n]} -> {now}); python bench/report.py --only {n}")
    for line in bad:
        print(line)
    print(f"{len(bad)} of {len(names)} sections stale", file=sys.stderr)
    return 1 if bad else 0


def page(sections: list[str]) -> str:
    return "\n".join(["# Results", "",
                      "Written by `make bench` (`python bench/report.py`): every figure the benchmarks print, on the "
                      "machine and at the date each section names. What a figure means and what limits it: the "
                      "benchmark's own docstring (`bench/<name>.py`) and the pages of `docs/`. Nothing here is "
                      "written by hand. Each section keeps a hash of the code and config files its figures depend "
                      "on: `python bench/report.py --stale` lists the sections whose inputs changed since they ran.",
                      ""] + [s for s in sections if s])


if __name__ == "__main__":
    main()
