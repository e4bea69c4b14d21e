"""grid_search on the crane's full-lever raise (seed 7.3): what a correction can do with a saturated
valve on a constant-flow supply."""
import re

from hydrodamp_tuner.grid_search import main


def test_at_full_lever_a_correction_only_bleeds_travel(tmp_path, capsys):
    rc = main(["--loads-kg", "0", "--p", "-0.05", "0.05", "--d", "0", "--out", str(tmp_path)])
    cap = capsys.readouterr()
    vals = dict(re.findall(r"^(\w+): (\S+)$", cap.out, re.M))
    # open loop, the saturated valve passes the pump's delivery to the cylinder (less a few % that
    # the relief spills at the pressure peaks)
    assert 90.0 < float(vals["load_0kg_open_loop_delivery_to_cylinder_pct"]) < 101.0
    # P* of either sign: the correction is clipped at the saturated top and opens the open centre on
    # the other half-waves, so the boom ends lower either way
    finals = dict(re.findall(r"P\* (-?[\d.]+) D\* 0: J/J_ol [\d.]+, final ([+-][\d.]+) deg", cap.err))
    assert set(finals) == {"-0.05", "0.05"}
    assert all(float(f) < -0.5 for f in finals.values()), finals
    assert rc == 1 and "no gain set meets the constraints" in cap.out
    assert vals["load_0kg_best_feasible_j_ratio"] == "nan"
    assert (tmp_path / "grid_search.png").stat().st_size > 10_000
