"""Bad files, one line each: every row of the table in docs/bad_input.md - a damaged bag,
description, schedule, plan, DBC or CAN mapping given to the command that reads it - is refused with
one line on stderr that names the file and the reason, exit 2, no traceback. The damages are made
here from the shipped, valid files; the table says which command reads which damaged file."""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from conftest import CONFIG, REPO

DOC = REPO / "docs" / "bad_input.md"


def rows() -> list[tuple[str, str, str]]:
    """(input, damage, command) of every row of the table."""
    out = []
    for line in DOC.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[0].isdigit():
            out.append((cells[1].strip("`"), cells[2], cells[3].strip("`")))
    return out


@pytest.fixture(scope="module")
def good_bag(tmp_path_factory) -> Path:
    """A valid open-loop bag of the excavator (the simulator, in-process: a second)."""
    out = tmp_path_factory.mktemp("bags") / "good"
    r = subprocess.run([sys.executable, "-m", "hydrodamp_bringup.simulated_bag", "--machine", "excavator",
                        "--cycle", "excavator_stop_after_lower", "--out", str(out)],
                       capture_output=True, text=True, timeout=300, cwd=REPO)
    assert r.returncode == 0, r.stderr
    return out


def _yaml_with(path: Path, text: str) -> None:
    path.write_text(text)


def damage_bag(good: Path, damage: str, where: Path) -> Path:
    bag = where / "bag"
    if damage == "missing":
        return bag
    if damage == "a file where the bag directory belongs":
        bag.write_text("not a bag\n")
        return bag
    shutil.copytree(good, bag)
    mcap = bag / "good.mcap"
    meta = bag / "metadata.yaml"
    size = mcap.stat().st_size
    if damage == "empty directory":
        shutil.rmtree(bag)
        bag.mkdir()
    elif damage == "metadata.yaml missing":
        meta.unlink()
    elif damage == "metadata.yaml empty":
        meta.write_text("")
    elif damage == "metadata.yaml not YAML":
        meta.write_text("rosbag2_bagfile_information: [\n")
    elif damage == "metadata.yaml of another format":
        meta.write_text("rosbag2_bagfile_information:\n  version: 9\n")
    elif damage == "the MCAP file missing":
        mcap.unlink()
    elif damage == "the MCAP file empty":
        mcap.write_bytes(b"")
    elif damage.startswith("the MCAP file truncated at "):
        share = float(damage.rsplit(" ", 1)[1].rstrip("%")) / 100.0
        mcap.write_bytes(mcap.read_bytes()[:int(size * share)])
    elif damage == "the MCAP file random bytes":
        mcap.write_bytes(os.urandom(size))
    elif damage == "wrong message types on the expected topics":
        # the lever's topic recorded as a pressure: a bag of another suite, or a mapping gone wrong
        text = meta.read_text().replace("sensor_msgs/msg/Joy", "sensor_msgs/msg/Temperature")
        meta.write_text(text)
        data = mcap.read_bytes().replace(b"sensor_msgs/msg/Joy", b"sensor_msgs/msg/Tmp")
        mcap.write_bytes(data)
    else:
        raise AssertionError(f"no such damage: {damage}")
    return bag


YAML_DAMAGES = {
    "missing": None,
    "empty": "",
    "a directory where the file belongs": None,
    "random bytes": None,
    "not YAML": "a: [1, 2\n",
    "a list at the top": "- 1\n- 2\n",
}


def damage_yaml(good: Path, damage: str, where: Path, suffix: str = ".yaml") -> Path:
    path = where / f"damaged{suffix}"
    if damage == "missing":
        return path
    if damage == "a directory where the file belongs":
        path.mkdir()
        return path
    if damage == "random bytes":
        path.write_bytes(os.urandom(4000))
        return path
    text = good.read_text()
    if damage in YAML_DAMAGES:
        _yaml_with(path, YAML_DAMAGES[damage])
    elif damage.startswith("truncated at "):
        share = float(damage.rsplit(" ", 1)[1].rstrip("%")) / 100.0
        path.write_text(text[:int(len(text) * share)])
    elif damage.startswith("value "):             # 'value <key path> = <yaml value>'
        key, _, value = damage[len("value "):].partition(" = ")
        data = yaml.safe_load(text)
        node = data
        parts = key.split(".")
        for p in parts[:-1]:
            node = node[int(p)] if isinstance(node, list) else node[p]
        node[int(parts[-1]) if isinstance(node, list) else parts[-1]] = yaml.safe_load(value)
        path.write_text(yaml.safe_dump(data, sort_keys=False))
    elif damage.startswith("duplicate key "):
        key = damage[len("duplicate key "):]
        m = re.search(rf"^({re.escape(key)}:.*)$", text, re.M)
        assert m, key
        path.write_text(text[:m.end()] + "\n" + m.group(1) + text[m.end():])
    else:
        raise AssertionError(f"no such damage: {damage}")
    return path


SOURCES = {"description": CONFIG / "excavator.yaml", "schedule": CONFIG / "gain_schedule_excavator.yaml",
           "plan": CONFIG / "tuning_excavator.yaml", "CAN mapping": CONFIG / "can_mapping_crane.yaml",
           "DBC": CONFIG / "crane.dbc"}


EXECUTABLES = {"hydrodamp": "hydrodamp_bringup.launcher", "tuner": "hydrodamp_tuner.cli",
               "bag_recover": "hydrodamp_bags.recovery", "controller_node": "hydrodamp_controller.controller_node",
               "can_bridge_node": "hydrodamp_can_bridge.can_bridge_node", "player": "hydrodamp_bags.player_node"}


def run_row(row, good_bag: Path, where: Path):
    """(the damaged file, the finished command) of one row."""
    kind, damage, command = row
    where.mkdir(parents=True)
    if kind == "bag":
        bad = damage_bag(good_bag, damage, where)
    elif kind == "DBC":
        bad = damage_yaml(SOURCES["DBC"], damage, where, ".dbc")
        mapping = yaml.safe_load(SOURCES["CAN mapping"].read_text())
        mapping["dbc"] = bad.name                  # the mapping names its DBC, relative to itself
        (where / "mapping.yaml").write_text(yaml.safe_dump(mapping, sort_keys=False))
    else:
        bad = damage_yaml(SOURCES[kind], damage, where)
        if kind == "CAN mapping":
            shutil.copy(SOURCES["DBC"], where)         # the DBC it names, beside it: only the mapping is damaged
    args = command.replace("MAPPING", str(where / "mapping.yaml")).replace("FILE", str(bad)).split()
    r = subprocess.run([sys.executable, "-m", EXECUTABLES[args[0]], *args[1:]], capture_output=True, text=True,
                       timeout=120, cwd=where, env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    return bad, r


@pytest.fixture(scope="module")
def results(good_bag, tmp_path_factory):
    """Every row's command, three at a time (each is a process start; the rows share nothing)."""
    from concurrent.futures import ThreadPoolExecutor
    base = tmp_path_factory.mktemp("damaged")
    with ThreadPoolExecutor(3) as pool:
        futures = {row: pool.submit(run_row, row, good_bag, base / f"row{i}") for i, row in enumerate(rows())}
        return {row: f.result() for row, f in futures.items()}


def test_the_table_covers_every_kind_of_file():
    kinds = {r[0] for r in rows()}
    assert kinds == {"bag", "description", "schedule", "plan", "CAN mapping", "DBC"} and len(rows()) >= 40


@pytest.mark.parametrize("row", rows(), ids=lambda r: f"{r[0]}: {r[1]}: {r[2].split()[0]}")
def test_a_damaged_file_is_refused_with_one_line(row, results):
    bad, r = results[row]
    lines = [ln for ln in r.stderr.splitlines() if ln.strip() and "Warning" not in ln and "warn(" not in ln]
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    assert "Traceback" not in r.stderr, r.stderr[-2000:]
    assert len(lines) == 1, r.stderr
    assert bad.name in lines[0], lines[0]
