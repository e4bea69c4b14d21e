"""The user's manual cannot drift from the code: every command shown in README.md and docs/ exists
(make target, `hydrodamp` / `tuner` sub-command, console script, `python -m` module, bench script,
`ros2 run` / `ros2 launch` target), every `--flag` it uses is one the command's --help lists, every
config name it uses resolves; the generated pages are current; the Foxglove layout names real
fields of the suite's topics; README stays short."""
from __future__ import annotations

import importlib.util
import json
import re
import shlex
import subprocess
import sys
from functools import lru_cache

import pytest

from conftest import REPO

PAGES = [REPO / "README.md"] + sorted((REPO / "docs").glob("*.md"))
SHELL = {"cd", "source", "export", "for", "done", "do", "cp", "kill", "colcon", "rosdep", "pip", "git", "chrt", "sudo"}


def console_scripts() -> dict[str, tuple[str, str]]:
    out = {}
    for setup in REPO.glob("src/*/setup.py"):
        for name, module in re.findall(r"'(\w+) = ([\w.]+):main'", setup.read_text()):
            out[name] = (setup.parent.name, module)
    return out


SCRIPTS = console_scripts()


def shown_commands() -> list[tuple[str, list[str]]]:
    """(page, argv) of every command line in the pages' code blocks."""
    out = []
    for page in PAGES:
        for block in re.findall(r"```(?:sh|bash|text|console)?\n(.*?)```", page.read_text(), re.S):
            for line in block.splitlines():
                line = line.split("  #")[0].strip().rstrip("&").strip()
                if not line or line.startswith("#") or line.startswith("<") or ":" in line.split()[0]:
                    continue
                try:
                    argv = shlex.split(line)
                except ValueError:
                    continue
                argv[0] = argv[0].removeprefix(".venv/bin/").removeprefix("../")
                if argv[0] in SHELL or argv[0].startswith("$"):
                    continue
                if argv[0] in {"make", "hydrodamp", "tuner", "python", "python3", "ros2"} or argv[0] in SCRIPTS:
                    out.append((page.name, argv))
    return out


COMMANDS = shown_commands()


@lru_cache(maxsize=None)
def help_text(*cmd: str) -> str:
    r = subprocess.run([sys.executable, *cmd, "--help"], capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 0, f"{cmd} --help: {r.stderr[-500:]}"
    return r.stdout


def make_targets() -> set[str]:
    return set(re.findall(r"^([\w-]+):", (REPO / "Makefile").read_text(), re.M))


def invocation(argv: list[str]) -> tuple[tuple[str, ...], list[str]] | None:
    """The python invocation whose --help covers ``argv``'s flags, and the arguments after it."""
    if argv[0] == "hydrodamp":
        return ("-m", "hydrodamp_bringup.launcher", argv[1]), argv[2:]
    if argv[0] == "tuner":
        return ("-m", "hydrodamp_tuner.cli", argv[1]), argv[2:]
    if argv[0] in ("python", "python3") and argv[1] == "-m":
        return ("-m", argv[2]), argv[3:]
    if argv[0] in ("python", "python3") and argv[1].startswith("bench/"):
        return (argv[1],), argv[2:]
    if argv[0] in SCRIPTS:
        return ("-m", SCRIPTS[argv[0]][1]), argv[1:]
    return None


def test_the_pages_show_commands():
    assert len(COMMANDS) > 40 and {a[0] for _, a in COMMANDS} >= {"make", "hydrodamp", "tuner", "python", "ros2"}


@pytest.mark.parametrize("page, argv", COMMANDS, ids=[f"{p}:{' '.join(a)[:70]}" for p, a in COMMANDS])
def test_every_shown_command_exists(page, argv):
    from hydrodamp_bringup.launcher import TOOLS
    from hydrodamp_common.config_files import resolve_config
    head = argv[0]
    if head == "make":
        assert argv[1] in make_targets(), f"{page}: make {argv[1]}: no such target"
        return
    if head == "ros2":
        if argv[1] == "run":
            assert SCRIPTS.get(argv[3], ("",))[0] == argv[2], f"{page}: ros2 run {argv[2]} {argv[3]}: no such script"
        elif argv[1] == "launch":
            assert (REPO / "src" / argv[2] / "launch" / argv[3]).exists(), f"{page}: no launch file {argv[2:4]}"
        return                                   # ros2 security ... : ros2cli's own
    if head == "hydrodamp":
        assert argv[1] in {"launch", *TOOLS}, f"{page}: hydrodamp {argv[1]}: no such sub-command"
    if head in ("python", "python3") and argv[1] == "-m":
        assert importlib.util.find_spec(argv[2]) is not None, f"{page}: python -m {argv[2]}: no such module"
    if head in ("python", "python3") and argv[1].endswith(".py"):
        assert (REPO / argv[1]).exists(), f"{page}: {argv[1]}: no such script"
    inv = invocation(argv)
    if inv is None:
        return
    cmd, rest = inv
    if rest and rest[0] == "--ros-args":          # a node: its -p names are its parameters
        text = help_text(*cmd)
        for i, a in enumerate(rest):
            if a == "-p":
                name = rest[i + 1].split(":=")[0]
                assert f"  {name} (default" in text, f"{page}: {argv[0]} has no parameter {name}"
        return
    text = help_text(*cmd)
    for a in rest:
        if a.startswith("--"):
            flag = a.split("=")[0]
            assert re.search(rf"(^|[\s\[,]){re.escape(flag)}\b", text), f"{page}: {' '.join(argv)}: {flag} not in its --help"
    # config names (not paths) resolve
    names = []
    for i, a in enumerate(rest):
        if a in ("--suite", "--machine", "--cycle", "--from") and i + 1 < len(rest):
            names.append(rest[i + 1])
        if a == "-p" and i + 1 < len(rest) and re.match(r"\w+\.(schedule|machine):=", rest[i + 1]):
            names.append(rest[i + 1].split(":=")[1])
    if head == "tuner" and argv[1] in ("offline", "evaluate", "live", "fleet", "stability") and rest:
        names.append(rest[0])
        if argv[1] == "evaluate" and len(rest) > 1:
            names.append(rest[1])
    for n in names:
        if "/" in n or n.endswith(".yaml") or n.endswith(".blf"):
            continue
        if "--cycle" in rest and n == rest[rest.index("--cycle") + 1]:
            from hydrodamp_common.operator_profile import load_profiles
            assert n in load_profiles(resolve_config("cycles")), f"{page}: no cycle {n}"
            continue
        assert resolve_config(n).exists(), f"{page}: {' '.join(argv)}: config {n} does not exist"


def test_the_generated_pages_are_current():
    r = subprocess.run([sys.executable, str(REPO / "docs" / "generate.py"), "--check"], capture_output=True,
                       text=True, timeout=120, cwd=REPO)
    assert r.returncode == 0, r.stderr


def test_the_foxglove_layout_names_fields_the_suite_publishes():
    from rosbags.typesys import Stores, get_typestore
    ts = get_typestore(Stores.ROS2_JAZZY)
    types = {"pressure": "sensor_msgs/msg/FluidPressure", "imu": "sensor_msgs/msg/Imu", "joint_states": "sensor_msgs/msg/JointState",
             "joy": "sensor_msgs/msg/Joy", "command": "std_msgs/msg/Float64MultiArray", "load_mass": "std_msgs/msg/Float64"}
    layout = json.loads((REPO / "config" / "foxglove_layout.json").read_text())
    paths = [p["value"] for c in layout["configById"].values() for p in c.get("paths", [])]
    assert len(paths) > 8
    from hydrodamp_common.topics import TOPICS
    patterns = {t.pattern for t in TOPICS}
    for path in paths:
        topic, _, field = path.partition(".")
        kind = next(k for k in types if k in topic.split("/")[-1] or k in topic.split("/")[-2])
        generic = re.sub(r"/hydrodamp/(main_boom|outer_boom|boom)/", "/hydrodamp/{section}/", topic)
        generic = re.sub(r"/hydrodamp/(estimator/)?outer_boom_tip/imu", r"/hydrodamp/\1{accelerometer}/imu", generic)
        assert generic in patterns, path           # the topic table (hydrodamp_common.topics)
        msg = ts.types[types[kind]]
        for part in re.sub(r"\[\d+\]", "", field).split("."):
            fields = getattr(msg, "__dataclass_fields__", {})
            assert part in fields, f"{path}: {part} not a field of {msg.__msgtype__}"
            sub = ts.types.get(str(fields[part].type).replace("__", "/"))     # a nested message
            msg = sub if sub is not None else msg


def test_readme_is_a_short_manual():
    text = (REPO / "README.md").read_text()
    assert len(text.splitlines()) < 200
    assert not re.search(r"\bissue \d+|\bsession \d+", text, re.I)
    for link in re.findall(r"\]\((docs/[^)#]+)", text):
        assert (REPO / link).exists(), link


def _report_module():
    spec = importlib.util.spec_from_file_location("bench_report", REPO / "bench" / "report.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_a_results_section_knows_what_it_depends_on_and_when_it_is_stale(tmp_path, capsys):
    report = _report_module()
    deps = {str(p.relative_to(REPO)) for p in report.inputs_of("fault_matrix")}
    # the script, a node it starts with -m, what that node imports in turn, the config files it names
    assert {"bench/fault_matrix.py", "src/hydrodamp_controller/hydrodamp_controller/controller_node.py",
            "src/hydrodamp_controller/hydrodamp_controller/supervisor.py",
            "src/hydrodamp_common/hydrodamp_common/sensor_plausibility.py",
            "config/can_mapping_excavator.yaml", "config/excavator.dbc", "config/excavator.yaml",
            "config/gain_schedule_excavator.yaml"} <= deps, sorted(deps)
    assert not any("hydrodamp_tuner" in d or d.startswith("config/wheel_loader") for d in deps), sorted(deps)
    # a section that runs another's script with other arguments depends on what that script does
    assert report.inputs_of("rest_hold_live") == report.inputs_of("rest_hold")
    assert "src/hydrodamp_second_plant/hydrodamp_second_plant/boom_node.py" in {
        str(p.relative_to(REPO)) for p in report.inputs_of("rest_hold_live")}
    page = tmp_path / "results.md"
    current = report.inputs_hash("controller_step")
    page.write_text(f"<!-- bench: controller_step -->\n<!-- inputs: {current} (n files) -->\n## controller_step\n"
                    "<!-- end -->\n<!-- bench: sim_speed -->\n<!-- inputs: 0123456789abcdef (n files) -->\n"
                    "<!-- end -->\n")
    assert report.stale(page, ["controller_step"]) == 0
    assert report.stale(page, ["controller_step", "sim_speed", "estimator_step"]) == 1
    out = capsys.readouterr().out
    assert "sim_speed: inputs changed since it ran" in out and "estimator_step: no inputs hash" in out
    assert "controller_step" not in out


def test_a_benchmark_runs_whole_output_is_kept_beside_its_figures(tmp_path):
    """The page keeps the figures; the log keeps what the run said on the way (a live bench's per-graph
    sample counts), so a figure that looks wrong can be checked against its run afterwards."""
    report = _report_module()
    report.BENCH = report.REPO = tmp_path
    (tmp_path / "fake.py").write_text('"""A fake benchmark."""\nimport sys\n'
                                      'print("[graph 1] 6081 samples in 12.6 s", file=sys.stderr)\n'
                                      'print("stop_pct: 12.8")\nprint("headline_deg: 0.018")\n')
    section = report.run("fake", ["--live"], {}, logs=tmp_path / "logs")
    assert "| stop_pct | 12.8 |" in section and "| **headline_deg** (headline) | 0.018 |" in section
    log = (tmp_path / "logs" / "fake.log").read_text()
    assert "--live" in log and "# exit 0" in log
    assert "stop_pct: 12.8" in log and "[graph 1] 6081 samples in 12.6 s" in log
