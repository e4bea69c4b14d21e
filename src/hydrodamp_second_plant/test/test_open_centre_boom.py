"""The second plant against what it models: static balance, edges, hoses, the pilot's play, the
asymmetry at rest, and that it owes nothing to the suite's physics."""
import ast
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hydrodamp_second_plant import open_centre_boom as ocb
from hydrodamp_second_plant.open_centre_boom import BoomParams, Edge, OpenCentreBoom

DT = 0.002


def run(boom, lever_of_t, seconds):
    angles = []
    for i in range(int(round(seconds / DT))):
        boom.step([lever_of_t(i * DT)], DT)
        angles.append(boom.truth().sections[0].angle)
    return np.degrees(np.array(angles))


@pytest.mark.parametrize("load", [0.0, 450.0])
def test_the_boom_at_rest_holds_its_load_on_the_bore_pressure(load):
    boom = OpenCentreBoom(BoomParams(load_kg=load), noise=False)
    a = run(boom, lambda t: 0.0, 5.0)
    assert abs(a[-1] - 35.0) < 0.05 and abs(a[-1] - a[0]) < 0.01          # the closed spool's leakage only
    p, y = boom.kernel, boom.y
    _, lever = ocb._geometry(y[ocb.THETA], p)
    # statics: the cylinder's torque carries the boom and the tip (through the bending spring)
    tip = (p.tip_mass * ocb.G * p.tip_radius * math.cos(y[ocb.THETA] + y[ocb.PHI]))
    gravity = p.boom_mass_moment * math.cos(y[ocb.THETA]) + tip
    f = y[ocb.P_BORE] * p.bore_area - y[ocb.P_ROD] * p.rod_area
    # balanced up to what the stuck rod's friction holds (Karnopp: at most the breakaway force)
    assert abs(f * lever - gravity) <= p.breakaway * abs(lever)
    assert abs(f * lever - gravity) < 0.1 * gravity


def test_edges_are_notched_then_progressive_and_differ_per_port():
    e = Edge(0.3, 0.9, 30.0, 3.0, 0.1)
    area = [ocb.edge_area(x, e.start, e.end, e.area_mm2, e.notch_mm2, e.notch_width) for x in (0.3, 0.35, 0.4, 0.65, 0.9, 1.0)]
    assert area[0] == 0.0 and area[1] == pytest.approx(1.5) and area[2] == pytest.approx(3.0)
    assert area[3] == pytest.approx(3.0 + 27.0 * 0.5 ** 2) and area[4] == area[5] == 30.0
    b = BoomParams()
    starts = {b.raise_in.start, b.raise_out.start, b.lower_in.start, b.lower_out.start}
    assert len(starts) == 4                                   # four overlaps: no single valve_overlap fits


def test_a_hose_half_drops_its_laminar_and_turbulent_pressure():
    p = ocb.kernel_params(BoomParams())
    q = 1e-3                                                  # 60 l/min
    r = 128 * p.viscosity * (0.5 * p.hose_length) / (math.pi * p.hose_diameter ** 4)
    a = math.pi / 4 * p.hose_diameter ** 2
    k = p.density * 0.5 * p.hose_loss_coefficient / (2 * a * a)
    dp = r * q + k * q * q
    assert ocb._hose(dp, p) == pytest.approx(q, rel=1e-9)
    assert ocb._hose(-dp, p) == pytest.approx(-q, rel=1e-9)


def test_the_pilot_has_play_and_the_spool_follows_the_current_only_beyond_it():
    boom = OpenCentreBoom(noise=False)
    boom.step([0.5], DT)
    assert boom.ref == pytest.approx(0.5 - boom.params.pilot_play)
    boom.step([0.5 - 0.5 * boom.params.pilot_play], DT)       # back inside the play: the spool stays
    assert boom.ref == pytest.approx(0.5 - boom.params.pilot_play)
    boom.step([0.0], DT)
    assert boom.ref == 0.0                                    # de-energised: centred by its springs


def test_under_load_a_small_current_lowers_the_boom_faster_than_it_raises_it():
    """The structure the rest watch guards against: near the overlaps the open centre has not closed
    and the pump cannot reach the load, while the bore's meter-out notch sees the whole load pressure."""
    sinker = replace(ocb.SINKER, load_kg=450.0)
    moved = {}
    for i in (0.33, -0.33):
        a = run(OpenCentreBoom(sinker, noise=False), lambda t, i=i: i if t < 1.0 else 0.0, 1.5)
        moved[i] = a[-1] - a[0]
    assert moved[-0.33] < -3.0 * abs(moved[0.33])


def test_the_ringing_after_a_stop_is_the_tip_on_the_bending_not_a_rigid_boom():
    """A stop at full lever: the tip rings near its bending mode (5.5 Hz empty, lower with load)
    and decays; with load it rings lower."""
    freq = {}
    for load in (0.0, 400.0):
        boom = OpenCentreBoom(BoomParams(load_kg=load), noise=False)
        acc = []
        for i in range(int(4.0 / DT)):
            boom.step([1.0 if 0.3 <= i * DT < 1.3 else 0.0], DT)
            acc.append(boom.truth().accelerometers[0, 1])
        x = np.array(acc[int(1.4 / DT):int(3.4 / DT)])
        x = x - x.mean()
        spec = np.abs(np.fft.rfft(x * np.hanning(len(x))))
        freq[load] = np.fft.rfftfreq(len(x), DT)[np.argmax(spec)]
        assert np.abs(x[-250:]).max() < 0.5 * np.abs(x[:250]).max()      # it decays
    assert 3.5 < freq[0.0] < 7.0 and freq[400.0] < 0.8 * freq[0.0]


def test_it_owes_nothing_to_the_suites_physics():
    """Written on its own: no import of hydrodamp_plant's models or the description's physics laws."""
    pkg = Path(ocb.__file__).parent
    for f in pkg.glob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            for n in names:
                assert not n.startswith(("hydrodamp_plant", "hydrodamp_common.orifice", "hydrodamp_common.machine",
                                         "hydrodamp_common.valve_characteristic", "hydrodamp_common.fluid",
                                         "hydrodamp_common.counterbalance_valve", "hydrodamp_common.planar_chain",
                                         "hydrodamp_common.description")), (f.name, n)


def test_with_noise_the_sensors_read_like_transducers():
    boom = OpenCentreBoom(BoomParams(load_kg=300.0), seed=3)
    rd = [boom.read_sensors() for _ in range(500)]
    p = np.array([r.p_wr[0] for r in rd])
    assert 0.2e5 < p.std() < 0.4e5                            # 0.3 bar of noise
    assert np.allclose(np.round(p / 0.12e5) * 0.12e5, p)     # quantised at 0.12 bar


def test_the_first_guess_is_20_to_50_percent_off_where_data_sheets_are_loose():
    """The commissioning path's starting point (config/open_centre_boom_first_guess.yaml) against the
    plant itself: wrong by 20-50 % in what data sheets give loosely, never by chance right."""
    from hydrodamp_common.config_files import resolve_config
    from hydrodamp_common.description import load_machine
    guess = load_machine(resolve_config("open_centre_boom_first_guess"))
    lumped = load_machine(resolve_config("open_centre_boom"))   # the plant's hoses and oil as one bulk modulus
    b = BoomParams()
    s = guess.sections[0]
    hose = math.pi / 4 * (b.hose_diameter_mm * 1e-3) ** 2 * b.hose_length_m
    truth_and_guess = {
        "bulk modulus": (lumped.fluid.bulk_modulus_p0, guess.fluid.bulk_modulus_p0),
        "line volume": (b.port_volume_l * 1e-3 + hose, s.line_raise.volume),
        "spool bandwidth": (b.spool_hz, s.valve.spool_frequency),
        "supply edge area": (b.raise_in.area_mm2 * 1e-6, s.valve.supply_to_workport.max_area),
        "tank edge area": (b.lower_out.area_mm2 * 1e-6, s.valve.workport_to_tank.max_area),
        "supply overlap": (b.raise_in.start, s.valve.supply_to_workport.start),
        "tank overlap": (b.lower_out.start, s.valve.workport_to_tank.start),
        "mass": (b.boom_mass_kg + b.tip_mass_kg, s.link.mass),
    }
    for name, (true, guessed) in truth_and_guess.items():
        off = abs(guessed / true - 1.0)
        assert 0.15 <= off <= 0.55, (name, true, guessed)
