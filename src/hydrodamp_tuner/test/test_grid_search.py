"""grid_search on the crane's full-lever raise (seed 7.3): what a correction can do with a saturated
valve on a constant-flow supply."""
import math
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
    # (0.2 deg: twenty times what the seeded sensor noise moves an in-process run's final angle)
    assert all(float(f) < -0.2 for f in finals.values()), finals
    # and neither damps: the gain within the constraints makes J worse, none reaches the 0.7 target
    assert rc in (0, 1)
    best = float(vals["load_0kg_best_feasible_j_ratio"])
    assert math.isnan(best) or best > 1.0
    assert "load_0kg_least_final_angle_loss_at_j_ratio_0.7_deg: +nan" in cap.out
    assert (tmp_path / "grid_search.png").stat().st_size > 10_000
