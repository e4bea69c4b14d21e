"""valve_command: the metering map from the machine description, its inverse, and the command it
shapes from lever and correction (lever held or at rest, any section of any machine)."""
import math

import numpy as np
import pytest

from hydrodamp_common.config_files import config_dir
from hydrodamp_common.description import load_machine
from hydrodamp_common.valve_characteristic import edge_area
from hydrodamp_controller.valve_command import EdgeMap, MeteringMap, metering_maps

MACHINES = ["crane", "excavator", "wheel_loader"]


def description_opening(edge, i_abs: float) -> float:
    """The description's own area law (the plant's valve_characteristic), normalised."""
    return edge_area(i_abs, edge.max_area, edge.start, edge.end, *edge.shape) / edge.max_area


@pytest.mark.parametrize("name", MACHINES)
def test_the_map_is_the_descriptions_metering_areas_and_its_inverse(name):
    m = load_machine(config_dir() / f"{name}.yaml")
    for section, shaper in zip(m.sections, metering_maps(m)):
        v = section.valve
        for i in np.linspace(0.0, 1.0, 101):
            assert shaper.opening(i) == pytest.approx(description_opening(v.supply_to_workport, i), abs=1e-12)
            assert shaper.opening(-i) == pytest.approx(-description_opening(v.workport_to_tank, i), abs=1e-12)
        # the inverse, inside the shaped region: back to the same current to within the table's step
        for i in np.linspace(v.supply_to_workport.start + 0.01, v.supply_to_workport.end - 0.01, 40):
            assert shaper.current(shaper.opening(i)) == pytest.approx(i, abs=2e-4)
        assert shaper.current(1.0) == pytest.approx(v.supply_to_workport.end)
        assert shaper.current(0.0) == 0.0


@pytest.mark.parametrize("name", MACHINES)
def test_no_demand_passes_the_lever_and_every_output_is_a_valid_current(name):
    m = load_machine(config_dir() / f"{name}.yaml")
    shaper = metering_maps(m)[0]
    p = 80e5
    for lever in np.linspace(-1.0, 1.0, 41):
        assert shaper.command(lever, 0.0, p) == lever            # exactly: open loop is open loop
        for demand in np.linspace(-1.0, 1.0, 21):
            assert -1.0 <= shaper.command(lever, demand, p) <= 1.0


def test_a_demand_is_never_confined_inside_the_overlap():
    """What the authority below the overlap once did: with the lever at rest the smallest demand
    already opens the edge (the current jumps beyond the overlap), whatever the authority."""
    m = load_machine(config_dir() / "excavator.yaml")
    shaper = metering_maps(m)[0]
    v = m.sections[0].valve
    for demand in (0.001, 0.01, 0.1):
        assert shaper.command(0.0, demand, 60e5) > v.supply_to_workport.start
        assert shaper.command(0.0, -demand, 60e5) < -v.workport_to_tank.start
    # with a held lever the demand adds to the lever's opening: at the saturated top a lowering
    # demand closes at once (the current falls below the edge's end)
    assert shaper.command(1.0, -0.1, 60e5) < v.supply_to_workport.end
    assert shaper.opening(shaper.command(1.0, -0.1, 60e5)) == pytest.approx(0.9, abs=1e-3)


def test_at_rest_a_compensated_section_moves_as_much_oil_down_as_up():
    """Load-sensing, post-compensated (the excavator): q_up = c_d A_PW m_up sqrt(2 dp_m / rho) and
    q_down = c_d A_WT m_down sqrt(2 p_WR / rho); the map makes them equal for equal demands."""
    m = load_machine(config_dir() / "excavator.yaml")
    shaper = metering_maps(m)[0]
    v, f, margin = m.sections[0].valve, m.fluid, m.supply.margin
    k = f.discharge_coefficient * math.sqrt(2.0 / f.density)
    for p_wr in (30e5, 80e5, 150e5):
        for demand in (0.05, 0.2):
            up = shaper.command(0.0, demand, p_wr)
            down = shaper.command(0.0, -demand, p_wr)
            q_up = k * edge_area(up, v.supply_to_workport.max_area, v.supply_to_workport.start, v.supply_to_workport.end,
                                 *v.supply_to_workport.shape) * math.sqrt(margin)
            q_down = k * edge_area(-down, v.workport_to_tank.max_area, v.workport_to_tank.start, v.workport_to_tank.end,
                                   *v.workport_to_tank.shape) * math.sqrt(p_wr)
            assert q_down == pytest.approx(q_up, rel=1e-3)


def test_at_rest_an_open_centre_raise_waits_for_the_bypass_to_build_the_load_pressure():
    """Open centre on a constant flow (the crane): a raise demand's current closes the bypass until
    the pump's flow through what is left of it would need more than p_WR: only then can oil enter."""
    m = load_machine(config_dir() / "crane.yaml")
    shaper = metering_maps(m)[1]
    v, f, q = m.sections[1].valve, m.fluid, m.supply.flow
    oc = v.open_centre
    k = f.discharge_coefficient * math.sqrt(2.0 / f.density)
    for p_wr in (50e5, 150e5):
        i = shaper.command(0.0, 1e-3, p_wr)
        a_pt = oc.max_area - edge_area(i, oc.max_area, oc.start, oc.end, *oc.shape)
        # the bypass passes (1 - demand) of the pump's flow at p_WR: the rest has to go into the port
        assert k * a_pt * math.sqrt(p_wr) == pytest.approx((1 - 1e-3) * q, rel=2e-3)
    # a higher load pressure needs the bypass closed further before anything rises
    assert shaper.command(0.0, 1e-3, 150e5) > shaper.command(0.0, 1e-3, 50e5)


def test_an_edge_shape_that_does_not_rise_is_refused():
    with pytest.raises(ValueError, match="must rise from 0 to 1"):
        EdgeMap(0.4, 0.9, (3.0, -2.0, 0.0, 0.0))       # ends at 1 but falls beyond u = 0.75
    with pytest.raises(ValueError, match="need 0 <= start < end <= 1"):
        EdgeMap(0.9, 0.4, (1.0, 0.0, 0.0, 0.0))


def test_a_linear_map_without_a_description_keeps_the_current_as_the_opening():
    shaper = MeteringMap.linear()
    for lever, demand in ((0.0, 0.1), (0.5, -0.2), (-0.3, 0.05)):
        assert shaper.command(lever, demand) == pytest.approx(lever + demand)
