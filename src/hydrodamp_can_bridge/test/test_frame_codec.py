"""Mapping, decoding and encoding against the shipped DBC: values, units, faults, valve currents."""
from pathlib import Path

import pytest

from hydrodamp_can_bridge.can_mapping import load_mapping
from hydrodamp_can_bridge.frame_codec import FrameDecoder, ValveEncoder
from hydrodamp_common.errors import ConfigError

CONFIG = Path(__file__).resolve().parents[3] / "config"
MAPPING = load_mapping(CONFIG / "can_mapping_crane.yaml")
DB = MAPPING.db


def frame(name, **values):
    m = DB.get_message_by_name(name)
    full = {s.name: 0 for s in m.signals}
    full.update(values)
    return m.frame_id, m.encode(full)


def sensor(topic, field=None):
    return next(i for i, s in enumerate(MAPPING.sensors) if s.topic == topic and (field is None or s.field == field))


def test_pressures_levers_angles_and_acceleration_decode_to_si():
    dec = FrameDecoder(MAPPING)
    fid, data = frame("WorkportPressures_OuterBoom", p_raise=123.45, p_lower=7.5)
    upd = dec.decode(fid, data, 10.0)
    i = sensor("/hydrodamp/outer_boom/pressure/raise")
    assert i in upd and dec.values[i] == pytest.approx(123.45e5) and dec.stamps[i] == 10.0
    assert dec.values[sensor("/hydrodamp/outer_boom/pressure/lower")] == pytest.approx(7.5e5)
    dec.decode(*frame("OperatorLevers", lever_main_boom=-1.0, lever_outer_boom=0.25), 10.0)
    assert dec.values[sensor("/hydrodamp/operator/joy", "axes[0]")] == pytest.approx(-1.0, abs=1e-4)
    assert dec.values[sensor("/hydrodamp/operator/joy", "axes[1]")] == pytest.approx(0.25, abs=1e-4)
    dec.decode(*frame("BoomAngles", theta=45.0, psi=120.5), 10.0)
    assert dec.values[sensor("/hydrodamp/joint_states", "position[1]")] == pytest.approx(0.0174533 * 120.5, rel=1e-5)
    dec.decode(*frame("TipAccelerometer", acc_along=-9.81, acc_across=1.5, acc_normal=0.0), 10.0)
    assert dec.values[sensor("/hydrodamp/outer_boom_tip/imu", "linear_acceleration.x")] == pytest.approx(-9.81, abs=0.01)


def test_bad_frames_are_counted_and_never_become_data():
    dec = FrameDecoder(MAPPING)
    i = sensor("/hydrodamp/main_boom/pressure/raise")
    dec.decode(*frame("WorkportPressures_MainBoom", p_raise=100.0, p_lower=5.0), 1.0)
    assert dec.decode(0x123, bytes(8), 1.1) == [] and dec.counts["unknown_id"] == 1
    fid, data = frame("WorkportPressures_MainBoom", p_raise=50.0, p_lower=5.0)
    assert dec.decode(fid, data[:6], 1.2) == [] and dec.counts["wrong_dlc"] == 1
    na = bytes([0xFF, 0xFF]) + data[2:]                                   # J1939 "not available"
    assert i not in dec.decode(fid, na, 1.3) and dec.counts["not_available"] == 1
    err = bytes([0x10, 0xFE]) + data[2:]                                  # J1939 error indicator
    assert i not in dec.decode(fid, err, 1.4) and dec.counts["error_indicator"] == 1
    high = (60000).to_bytes(2, "little") + data[2:]                       # 600 bar: beyond the DBC's 500
    assert i not in dec.decode(fid, high, 1.5) and dec.counts["out_of_range"] == 1
    assert dec.decode(fid, data, 1.6, is_error_frame=True) == [] and dec.counts["error_frames"] == 1
    assert dec.values[i] == pytest.approx(100e5) and dec.stamps[i] == 1.0   # the last good value, untouched
    assert "600" in dec.last_fault or "error" in dec.last_fault


def test_staleness_follows_each_sensors_timeout():
    dec = FrameDecoder(MAPPING)
    dec.decode(*frame("WorkportPressures_MainBoom", p_raise=1.0, p_lower=1.0), 5.0)
    dec.decode(*frame("OperatorLevers", lever_main_boom=0.0, lever_outer_boom=0.0), 5.0)
    stale = set(dec.stale(5.1))                                           # pressures: 50 ms, levers: 200 ms
    assert sensor("/hydrodamp/main_boom/pressure/raise") in stale
    assert sensor("/hydrodamp/operator/joy", "axes[0]") not in stale
    assert sensor("/hydrodamp/outer_boom/pressure/raise") in stale        # never received


def test_valve_current_goes_to_the_coil_of_its_sign_with_range_and_deadband():
    enc = ValveEncoder(MAPPING, current_max_ma=1500.0, deadband=0.05)
    assert enc.coil_currents(0, 0.5) == (750.0, 0.0)
    assert enc.coil_currents(0, -1.0) == (0.0, 1500.0)
    assert enc.coil_currents(0, -1.7) == (0.0, 1500.0)
    assert enc.coil_currents(1, 0.04) == (0.0, 0.0)
    assert enc.coil_currents(1, float("nan")) == (0.0, 0.0)
    msg = DB.get_message_by_name("ValveCommand_OuterBoom")
    alive = []
    for _ in range(260):
        fid, data = enc.encode(1, -0.3)
        d = msg.decode(data)
        alive.append(d["alive"])
    assert fid == msg.frame_id and d["i_raise"] == 0 and d["i_lower"] == 450
    assert alive[:3] == [0, 1, 2] and max(alive) == 250 and alive[251] == 0   # the counter wraps at its DBC maximum
    with pytest.raises(ValueError, match="current_max_ma"):
        ValveEncoder(MAPPING, 0.0, 0.0)


@pytest.mark.parametrize("edit,key,reason", [
    (lambda t: t.replace("signal: p_raise, scale", "signal: p_rise, scale", 1), "sensors[0].signal", "no such signal"),
    (lambda t: t.replace("message: WorkportPressures_MainBoom", "message: Nope", 1), "sensors[0].message", "no such message"),
    (lambda t: t.replace("field: fluid_pressure", "field: pressure", 1), "sensors[0].field", "not a field"),
    (lambda t: t.replace("type: FluidPressure", "type: Float64", 1), "sensors[0].type", "must be one of"),
    (lambda t: t.replace("timeout_s: 0.05", "timeout_s: -1", 1), "sensors[0].timeout_s", "positive"),
    (lambda t: t.replace("raise_signal: i_raise", "raise_signal: i_up", 1), "valves[0].raise_signal", "no such signal"),
])
def test_a_mapping_that_does_not_fit_the_dbc_is_refused(edit, key, reason, tmp_path):
    (tmp_path / "crane.dbc").write_text((CONFIG / "crane.dbc").read_text())
    f = tmp_path / "mapping.yaml"
    f.write_text(edit((CONFIG / "can_mapping_crane.yaml").read_text()))
    with pytest.raises(ConfigError) as e:
        load_mapping(f)
    assert e.value.key == key and reason in e.value.reason and str(f) in str(e.value)


def test_a_malformed_dbc_is_refused_with_the_reason(tmp_path):
    (tmp_path / "crane.dbc").write_text((CONFIG / "crane.dbc").read_text().replace("SG_ p_lower : 16|16@1+", "SG_ p_lower : 16|16@1x", 1))
    f = tmp_path / "mapping.yaml"
    f.write_text((CONFIG / "can_mapping_crane.yaml").read_text())
    with pytest.raises(ConfigError) as e:
        load_mapping(f)
    assert e.value.key == "dbc" and "not a valid DBC" in e.value.reason
