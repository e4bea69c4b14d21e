"""Every file kind refuses an unknown key at any depth, with its full path and the nearest known key.

A typo deep in a file (``cots:`` for ``cost:`` under an episode) used to run and be ignored; here
each loader gets one at the deepest level its schema has, and one command shows the user's view:
one line, exit 2.
"""
from __future__ import annotations

import shutil
import subprocess
import sys

import pytest
import yaml

from conftest import CONFIG, REPO
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.strict_keys import VALUE, Each, Keys, ListOf, check_keys


def test_check_keys_walks_every_depth_and_names_the_nearest_key():
    schema = Keys({"a": Keys({"bb": VALUE, "cc": VALUE}), "e": Each(Keys({"cost": VALUE})),
                   "l": ListOf(Keys({"x": VALUE}))})
    check_keys({"a": {"bb": 1}, "e": {"one": {"cost": 2}}, "l": [{"x": 3}]}, schema)
    for data, msg in (({"a": {"bbx": 1}}, r"a\.bbx: 1: unknown key \(did you mean 'bb'\?\)"),
                      ({"e": {"one": {"cots": 1}}}, r"e\.one\.cots: 1: unknown key \(did you mean 'cost'\?\)"),
                      ({"l": [{"x": 1}, {"zzz": 2}]}, r"l\[1\]\.zzz: 2: unknown key; allowed here: x"),
                      ({"q": 1}, r"q: 1: unknown key; allowed here: a, e, l")):
        with pytest.raises(ConfigError, match=msg):
            check_keys(data, schema)


def _typo(tmp_path, name: str, edit) -> str:
    d = yaml.safe_load((CONFIG / name).read_text())
    edit(d)
    out = tmp_path / name
    for side in ("crane.dbc", "excavator.dbc"):          # a CAN mapping names its DBC relative to itself
        (tmp_path / side).write_text((CONFIG / side).read_text())
    out.write_text(yaml.safe_dump(d, sort_keys=False))
    return str(out)


def _rename(d: dict, old: str, new: str) -> None:
    d[new] = d.pop(old)


def _first(d: dict):
    return d[next(iter(d))]


CASES = [
    ("plan", "tuning_excavator.yaml",
     lambda d: _first(d["episodes"]).__setitem__("cots", {"kind": "j_psi"}),
     r"episodes\.\w+\.cots: .*unknown key \(did you mean 'cost'\?\)"),
    ("plan", "tuning_excavator.yaml",
     lambda d: _rename(d["gains"]["P"], "upper", "uper"),
     r"gains\.P\.uper: .*unknown key \(did you mean 'upper'\?\)"),
    ("schedule", "gain_schedule_excavator.yaml",
     lambda d: _rename(d["sections"]["boom"]["raise"], "D", "DD"),
     r"sections\.boom\.raise\.DD: .*unknown key \(did you mean 'D'\?\)"),
    ("description", "excavator.yaml",
     lambda d: _rename(d["sections"][0]["cylinder"], next(iter(d["sections"][0]["cylinder"])),
                       next(iter(d["sections"][0]["cylinder"])) + "x"),
     r"sections\[0\]\.cylinder\.\w+x: .*unknown key \(did you mean '\w+'\?\)"),
    ("suite", "suite_excavator.yaml",
     lambda d: _rename(d["nodes"][1], "params", "parms"),
     r"nodes\[1\]\.parms: .*unknown key \(did you mean 'params'\?\)"),
    ("CAN mapping", "can_mapping_excavator.yaml",
     lambda d: d["sensors"][0].__setitem__("scael", 1e5),
     r"sensors\[0\]\.scael: .*unknown key \(did you mean 'scale'\?\)"),
    ("CAN mapping", "can_mapping_excavator.yaml",
     lambda d: _rename(d["valves"][0]["feedback"], "timeout_s", "timout_s"),
     r"valves\[0\]\.feedback\.timout_s: .*unknown key \(did you mean 'timeout_s'\?\)"),
]


@pytest.mark.parametrize("kind,name,edit,msg", CASES, ids=[f"{c[0]}:{c[3][:30]}" for c in CASES])
def test_a_deep_typo_is_refused_with_its_path_and_the_nearest_key(tmp_path, kind, name, edit, msg):
    from hydrodamp_bringup.suite import load_suite
    from hydrodamp_can_bridge.can_mapping import load_mapping
    from hydrodamp_common.description import load_machine
    from hydrodamp_controller.gain_schedule import load_schedule
    from hydrodamp_tuner.plan import load_plan
    load = {"plan": load_plan, "schedule": lambda p: load_schedule(p, ["boom"]), "description": load_machine,
            "suite": load_suite, "CAN mapping": load_mapping}[kind]
    path = _typo(tmp_path, name, edit)
    with pytest.raises(ConfigError, match=msg):
        load(path)


def test_tuner_offline_refuses_the_typo_in_one_line_with_exit_2(tmp_path):
    path = _typo(tmp_path, "tuning_excavator.yaml",
                 lambda d: _first(d["episodes"]).__setitem__("cots", {"kind": "j_psi"}))
    r = subprocess.run([sys.executable, "-m", "hydrodamp_tuner.cli", "offline", path, "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, cwd=REPO, timeout=120)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "cots" in lines[0] and "did you mean 'cost'?" in lines[0], r.stderr
    assert not (tmp_path / "o").exists()


def test_a_shipped_description_copied_out_still_extends_what_it_extended(tmp_path):
    """``cp config/open_centre_boom_first_guess.yaml my_boom.yaml`` (the guide's first step): its bare
    ``extends: open_centre_boom.yaml`` is found in config/; a file beside the copy of that name wins,
    and a name in neither place is refused with the file's name."""
    from hydrodamp_common.config_files import read_yaml_extends
    from hydrodamp_common.description import load_machine
    from hydrodamp_common.errors import ConfigError
    mine = tmp_path / "my_boom.yaml"
    shutil.copy(REPO / "config" / "open_centre_boom_first_guess.yaml", mine)
    assert load_machine(mine).name == "open_centre_boom_first_guess"
    assert float(read_yaml_extends(mine)["fluid"]["bulk_modulus_p0_pa"]) == 1.2e9
    beside = yaml.safe_load((REPO / "config" / "open_centre_boom.yaml").read_text())
    beside["fluid"]["density_kg_m3"] = 900
    (tmp_path / "open_centre_boom.yaml").write_text(yaml.safe_dump(beside))
    assert read_yaml_extends(mine)["fluid"]["density_kg_m3"] == 900
    mine.write_text(mine.read_text().replace("extends: open_centre_boom.yaml", "extends: no_such_boom.yaml"))
    with pytest.raises(ConfigError, match="no_such_boom"):
        read_yaml_extends(mine)
