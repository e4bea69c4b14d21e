#!/usr/bin/env python3
"""Run the benchmarks and write docs/results.md: every figure they print, the machine they ran on and
the date, the seed's figure beside each where there is one.

Each benchmark prints ``name: value`` lines, its headline last; this script runs them one after the
other (as ``make bench`` does), keeps what they print, and writes one section per benchmark. With
``--only NAME ...`` only those run and the other sections of the existing page are kept as they
were (each section says when and on what it ran).

    python bench/report.py [--only stop_damping calibration] [--out docs/results.md]
"""
from __future__ import annotations

import argparse
import os
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

BENCH = Path(__file__).resolve().parent
REPO = BENCH.parent
LINE = re.compile(r"^([A-Za-z_][\w.\-]*): (\S.*)$")

# script, arguments, the seed's figures (figure name -> what the seed reports, where)
BENCHMARKS = [
    ("controller_step", [], {}),
    ("calibration", [], {}),
    ("live_fine_tuning", [], {}),
    ("es_convergence", [], {"iterations_to_5pct": "about 1000 iterations to converge (Fig. 30)"}),
    ("schedule_quality", [], {}),
    ("stop_damping", [], {"stop_reduction_pct_crane_rest_after_raise": "about 30 % on the sudden stop after a raise (7.4, test condition 2)"}),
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


def run(name: str, args: list[str], seed: dict[str, str]) -> str:
    script = BENCH / f"{name}.py"
    t0 = time.monotonic()
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE=os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST"))
    print(f"[{time.strftime('%H:%M:%S')}] {name} {' '.join(args)}", file=sys.stderr, flush=True)
    r = subprocess.run([sys.executable, str(script), *args], capture_output=True, text=True, cwd=REPO, env=env)
    took = time.monotonic() - t0
    figures = [(m.group(1), m.group(2)) for m in map(LINE.match, r.stdout.splitlines()) if m]
    head = [f"<!-- bench: {name} -->", f"## {name}", "", first_line(script), "",
            f"`python bench/{name}.py{' ' + ' '.join(args) if args else ''}`: {time.strftime('%Y-%m-%d %H:%M')}, "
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
    args = ap.parse_args()
    names = [b[0] for b in BENCHMARKS]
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


def page(sections: list[str]) -> str:
    return "\n".join(["# Results", "",
                      "Written by `make bench` (`python bench/report.py`): every figure the benchmarks print, on the "
                      "machine and at the date each section names. What a figure means and what limits it: the "
                      "benchmark's own docstring (`bench/<name>.py`) and the pages of `docs/`. Nothing here is "
                      "written by hand.", ""] + [s for s in sections if s])


if __name__ == "__main__":
    main()
