"""`hydrodamp valve-test`: the valve's thresholds, measured on the running machine (or a plant node).

    hydrodamp valve-test --machine open_centre_boom_first_guess --hold-enable      (on the simulator)
    hydrodamp valve-test --machine my_boom --write-description out/valve_test/my_boom_valve_tested.yaml

The model-free threshold test of the service tools (hydrodamp_tuner.valve_test): slow current ramps
away from centre, lowering and raising in turn, ``--repeats`` times each; for each direction the
current where the first edge passes oil (a workport pressure leaves its trend), where the boom starts
to move (the edge that meters the load) and where its speed saturates, with their spread over the
repeats. Nothing else may command the valve (stop the controller first: the test refuses to start
beside another publisher of the valve command). The operator holds the enable
(``/hydrodamp/tuning/enable``, the dead-man of commissioning) for the test to run: released, the
current goes to zero at once and the ramp is run again once it is held again; on a simulator
``--hold-enable`` holds it. Moving the lever stops the test (zero current, exit 4), as does a
sensor that goes silent; the boom stays within ``--travel-limit-deg`` of where it started.

Outputs in ``--out``: ``valve_test.yaml`` (every ramp and the thresholds), ``valve_test.md`` (the
table) and ``valve_test.png`` (each ramp's pressures and angle against the current, onsets marked).
``--write-description FILE``: a description that ``extends:`` the one given with the measured
overlaps - the supply edge's ``start`` the raising motion's onset, the tank edge's the lowering
one's - which the controller's metering maps then invert (hydrodamp_controller.valve_command) and
``hydrodamp calibrate --valve-test valve_test.yaml`` keeps fixed.

Exit code: 0 measured (and written); 1 failed or interrupted; 2 bad input; 3 refused: another node
commands the valve, or a direction whose motion onset no repeat found inside its range (nothing is
written for it); 4 stopped: the lever moved or a sensor went silent or NaN.
"""
from __future__ import annotations

import os
import sys
import threading
import time
from pathlib import Path

from hydrodamp_common import cli
from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.errors import ConfigError, TuningError

EXIT_REFUSED = 3
EXIT_STOPPED = 4
DISCOVERY_S = 1.5           # before the check that nothing else commands the valve
EDGES = {"raise": "supply_to_workport", "lower": "workport_to_tank"}


def settings_from(a):
    from .valve_test import RampSettings
    try:
        return RampSettings(start_current=a.start_current, ramp_rate=a.ramp_rate, fast_rate=a.fast_rate,
                            max_current=a.max_current, travel_limit_deg=a.travel_limit_deg,
                            motion_confirm_deg=a.motion_confirm_deg, settle_s=a.settle_s, repeats=a.repeats)
    except ValueError as e:
        name = str(e).split(" ", 1)[0]
        raise ConfigError(f"--{name.replace('_', '-')}", getattr(a, name, None), str(e)) from None


def result_data(machine_name: str, section: str, settings, results, summary, records) -> dict:
    def ramp(r, rec) -> dict:
        num = (lambda v: None if v is None else round(abs(v), 4))
        return {"direction": "raise" if r.direction > 0 else "lower", "repeat": r.repeat,
                "first_flow": num(r.first_flow.current if r.first_flow else None),
                "first_flow_signal": r.first_flow.signal if r.first_flow else None,
                "motion": num(r.motion.current if r.motion else None), "saturation": num(r.saturation),
                "end": rec.end, "why": r.why}
    return {"machine": machine_name, "section": section,
            "settings": {k: getattr(settings, k) for k in ("start_current", "ramp_rate", "fast_rate", "max_current",
                                                            "travel_limit_deg", "repeats")},
            "thresholds": {d: {k: v.as_dict() for k, v in row.items()} for d, row in summary.items()},
            "ramps": [ramp(r, rec) for r, rec in zip(results, records)]}


def table_text(data: dict) -> str:
    lines = [f"# Valve test: {data['machine']}, section {data['section']}", "",
             "| direction | threshold | mean | spread | found |", "|---|---|---|---|---|"]
    for d, row in data["thresholds"].items():
        for k, v in row.items():
            mean = "-" if v["mean"] is None else f"{v['mean']:.3f}"
            spread = "-" if v["spread"] is None else f"{v['spread']:.3f}"
            lines.append(f"| {d} | {k.replace('_', ' ')} | {mean} | {spread} | {v['found']} of {v['of']} |")
    lines += ["", "| ramp | first flow (signal) | motion | saturation | ended | not found |", "|---|---|---|---|---|---|"]
    for r in data["ramps"]:
        ff = "-" if r["first_flow"] is None else f"{r['first_flow']:.3f} ({r['first_flow_signal']})"
        mo = "-" if r["motion"] is None else f"{r['motion']:.3f}"
        sa = "-" if r["saturation"] is None else f"{r['saturation']:.3f}"
        lines.append(f"| {r['direction']} {r['repeat'] + 1} | {ff} | {mo} | {sa} | {r['end']} | {r['why'] or '-'} |")
    return "\n".join(lines) + "\n"


def plot(path: Path, records, results) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex="col")
    for col, d in enumerate((-1, 1)):
        for rec, r in zip(records, results):
            if rec.direction != d:
                continue
            a = rec.arrays()
            i = np.abs(a["current"])
            axes[0, col].plot(i, a["p_wr"] / 1e5, lw=0.7, label=f"p_WR {rec.repeat + 1}")
            axes[0, col].plot(i, a["p_wl"] / 1e5, lw=0.7, ls="--", label=f"p_WL {rec.repeat + 1}")
            axes[1, col].plot(i, np.degrees(a["angle"] - a["angle"][0]), lw=0.7, label=f"ramp {rec.repeat + 1}")
            for onset, style in ((r.first_flow, ":"), (r.motion, "-")):
                if onset is not None:
                    for ax in axes[:, col]:
                        ax.axvline(abs(onset.current), color="k", ls=style, lw=0.6)
        axes[0, col].set_title(f"{'raise' if d > 0 else 'lower'}: first flow (dotted), motion (solid)")
        axes[0, col].set_ylabel("bar")
        axes[1, col].set_ylabel("angle change, deg")
        axes[1, col].set_xlabel("|current|")
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def described_overlaps(data: dict, section: str, summary) -> dict:
    """The edges' new ``start`` from the motion onsets; a ConfigError where one cannot be written."""
    sec = next(s for s in data["sections"] if s["name"] == section)
    out = {}
    for d, edge in EDGES.items():
        m = summary.get(d, {}).get("motion")
        if m is None or m.mean is None:
            raise TuningError(f"no {d} motion onset was found: the {edge} overlap cannot be written")
        end = float(sec["valve"][edge]["end"])
        if not m.mean < end - 0.05:
            raise TuningError(f"the {d} motion onset {m.mean:.3f} is not below the {edge} edge's end {end:g} - 0.05")
        out[edge] = round(m.mean, 4)
    return out


def write_description(path: Path, source: Path, machine_name: str, section: str, overlaps: dict) -> None:
    import yaml
    rel = os.path.relpath(source, path.resolve().parent)
    body = {"extends": rel, "name": f"{machine_name}_valve_tested",
            "sections": [{"name": section, "valve": {e: {"start": v} for e, v in overlaps.items()}}]}
    header = (f"# {machine_name} with the overlaps `hydrodamp valve-test` measured (the motion onsets, with the\n"
              f"# pilot's hysteresis as a correction from rest meets it); valve_test.yaml beside it has the rest\n")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(header + yaml.safe_dump(body, sort_keys=False))


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("hydrodamp valve-test", __doc__)
    ap.add_argument("--machine", required=True, help="the machine's description: a name in config/ or a path")
    ap.add_argument("--section", default="", help="the section to test (default: the first)")
    ap.add_argument("--out", default="out/valve_test", help="directory of the results")
    ap.add_argument("--write-description", default="", metavar="FILE",
                    help="write a description extending --machine with the measured overlaps")
    ap.add_argument("--hold-enable", action="store_true", help="hold the dead-man itself (simulator only)")
    ap.add_argument("--angle-topic", default="", help="JointState topic of the angle sensors (default: /hydrodamp/joint_states)")
    ap.add_argument("--repeats", type=int, default=3, help="ramps per direction")
    ap.add_argument("--start-current", type=float, default=0.05, help="each ramp's first current, below any overlap")
    ap.add_argument("--ramp-rate", type=float, default=0.02, help="slow ramp through the overlaps, per second")
    ap.add_argument("--fast-rate", type=float, default=0.25, help="ramp after motion, towards saturation, per second")
    ap.add_argument("--max-current", type=float, default=1.0, help="no ramp goes beyond")
    ap.add_argument("--travel-limit-deg", type=float, default=8.0, help="the boom stays within this of its start")
    ap.add_argument("--motion-confirm-deg", type=float, default=1.0, help="moved this far: motion, the ramp goes faster")
    ap.add_argument("--settle-s", type=float, default=3.0, help="at zero current before each ramp")
    ap.add_argument("--timeout-s", type=float, default=20.0, help="for the first sensor samples")
    ap.add_argument("--force", action="store_true", help="replace existing outputs")
    a = ap.parse_args(argv)

    def body() -> int:
        from hydrodamp_common.config_files import read_yaml_extends
        from hydrodamp_common.description import load_machine
        from hydrodamp_common.topics import JOINT_STATES
        settings = settings_from(a)
        path = resolve_config(a.machine)
        machine = load_machine(path)
        section = a.section or machine.section_names[0]
        if section not in machine.section_names:
            raise ConfigError("--section", section, f"not a section of {machine.name} ({', '.join(machine.section_names)})")
        if machine.sensors.angles is None and not a.angle_topic:
            raise ConfigError("--machine", a.machine, "has no angle sensors (sensors.angles): the motion onset needs "
                                                      "one, or --angle-topic")
        out = Path(a.out)
        cli.refuse_existing(out / "valve_test.yaml", a.force, "out")
        desc_out = Path(a.write_description) if a.write_description else None
        if desc_out is not None:
            cli.refuse_existing(desc_out, a.force, "write-description")
        records, proc, why = run_live(machine, section, settings, a.angle_topic or JOINT_STATES.pattern, a.hold_enable,
                                      a.timeout_s)
        if why == "refused":
            return EXIT_REFUSED
        from .valve_test import analyse_ramp, summarise
        q_pa = machine.sensors.pressure.resolution
        q_rad = machine.sensors.angles.resolution if machine.sensors.angles else 0.0
        results = [analyse_ramp(r, q_pa, q_rad) for r in records]
        summary = summarise(results)
        data = result_data(machine.name, section, settings, results, summary, records)
        import yaml
        out.mkdir(parents=True, exist_ok=True)
        (out / "valve_test.yaml").write_text("# written by hydrodamp valve-test\n" + yaml.safe_dump(data, sort_keys=False))
        text = table_text(data)
        (out / "valve_test.md").write_text(text)
        if records:
            plot(out / "valve_test.png", records, results)
        print(text)
        if proc.aborted:
            print(f"hydrodamp valve-test: stopped: {proc.aborted}; {len(records)} ramp(s) kept in {out}", file=sys.stderr)
            return EXIT_STOPPED
        missing = [d for d, row in summary.items() if row["motion"].mean is None]
        if missing:
            print(f"hydrodamp valve-test: refused: no {' or '.join(missing)} motion onset up to |current| "
                  f"{settings.max_current:g} in any repeat; nothing written for it", file=sys.stderr)
            return EXIT_REFUSED
        if desc_out is not None:
            overlaps = described_overlaps(read_yaml_extends(path), section, summary)
            write_description(desc_out, path, machine.name, section, overlaps)
            load_machine(desc_out)          # what was written must load
            print(f"wrote {desc_out} ({', '.join(f'{e}.start {v:.3f}' for e, v in overlaps.items())})")
        print(f"wrote {out / 'valve_test.yaml'}, {out / 'valve_test.md'}, {out / 'valve_test.png'}")
        return 0
    return cli.run("hydrodamp valve-test", body, a.debug)


def run_live(machine, section: str, settings, angle_topic: str, hold_enable: bool, timeout_s: float):
    """Run the procedure against the running graph: (records, procedure, "refused" or None)."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from hydrodamp_common.ros_runtime import loopback_default

    from .valve_test_node import ValveTestNode
    loopback_default()
    rclpy.init()
    node = ValveTestNode(machine, section, settings, angle_topic, hold_enable)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    spin = threading.Thread(target=ex.spin, daemon=True)
    spin.start()
    proc = node.proc
    try:
        end = time.monotonic() + timeout_s
        while node.samples == 0 and not node.finished.is_set():
            if time.monotonic() > end:
                raise TuningError(f"no pressure samples of section {section} in {timeout_s:g} s: is the plant or the "
                                  "CAN bridge running?")
            time.sleep(0.05)
        time.sleep(DISCOVERY_S)
        others = node.other_commanders()
        if others:
            node.finish("refused")
        if node.stopped == "refused":
            print(f"hydrodamp valve-test: refused: {max(others, 1)} other node(s) publish the valve command (a "
                  "controller?): stop them first", file=sys.stderr)
            return [], proc, "refused"
        if not hold_enable:
            print("hold the enable (/hydrodamp/tuning/enable) to run the test; the lever stops it", file=sys.stderr)
        shown = 0
        while True:
            finished = node.finished.wait(0.1)
            while shown < len(proc.records):
                r = proc.records[shown]
                shown += 1
                print(f"ramp {shown}/{len(proc.plan)}: {'raise' if r.direction > 0 else 'lower'}, ended at "
                      f"|current| {abs(r.current[-1]) if r.current else 0.0:.2f} ({r.end})", file=sys.stderr, flush=True)
            if finished:
                break
        if node.stopped == "refused":
            print(f"hydrodamp valve-test: refused: {max(node.other_commanders(), 1)} other node(s) publish the valve "
                  "command (a controller?), found during the test: stop them first; nothing written", file=sys.stderr)
            return [], proc, "refused"
        for ev in proc.events:
            print(ev, file=sys.stderr)
        return list(proc.records), proc, None
    except KeyboardInterrupt:
        node.finish("interrupted")
        raise
    finally:
        node.finish(node.stopped)
        time.sleep(0.05)
        ex.shutdown(timeout_sec=5.0)
        spin.join(timeout=5.0)
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    raise SystemExit(main())
