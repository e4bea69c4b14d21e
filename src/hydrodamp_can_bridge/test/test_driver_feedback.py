"""The valve drivers' feedback check, on the shipped crane mapping, without a bus."""
import math
from pathlib import Path

import pytest

from hydrodamp_can_bridge.can_mapping import load_mapping
from hydrodamp_can_bridge.driver_feedback import DriverFeedbackMonitor
from hydrodamp_common.errors import ConfigError

CONFIG = Path(__file__).resolve().parents[3] / "config"
MAPPING = load_mapping(CONFIG / "can_mapping_crane.yaml")
FB = MAPPING.db.get_message_by_name("ValveFeedback_MainBoom")


def frame(i_raise=0, i_lower=0, fault=0) -> bytes:
    return FB.encode({"i_raise": i_raise, "i_lower": i_lower, "fault": fault})


def test_a_driver_that_follows_is_healthy_and_a_short_lag_is_not_a_fault():
    mon = DriverFeedbackMonitor(MAPPING, 3000.0)
    assert mon.fault(0, 0.0).startswith("driver feedback ValveFeedback_MainBoom missing (never received")
    mon.sent(0, 1500.0, 0.0)
    assert mon.decode(FB.frame_id, frame(1500), 1.0)
    assert mon.fault(0, 1.01) is None and mon.measured(0) == pytest.approx(0.5)
    # the command steps to 2400 mA; the coil follows within its lag, shorter than mismatch_s (0.1 s)
    mon.sent(0, 2400.0, 0.0)
    mon.decode(FB.frame_id, frame(1600), 1.02)
    assert mon.fault(0, 1.02) is None
    mon.decode(FB.frame_id, frame(2000), 1.06)
    assert mon.fault(0, 1.06) is None
    mon.decode(FB.frame_id, frame(2390), 1.08)
    assert mon.fault(0, 1.08) is None            # back within tolerance: the mismatch clock restarts
    # a correction that slews 400 mA a frame: the report answers the frame before, not a fault
    for k in range(8):                           # 0 -> 2800 mA in 70 ms
        mon.sent(0, 400.0 * k, 0.0)
        mon.decode(FB.frame_id, frame(400 * max(k - 1, 0)), 1.1 + 0.01 * k)
        assert mon.fault(0, 1.1 + 0.01 * k) is None, k


def test_missing_faulty_and_not_following_drivers_are_faults():
    mon = DriverFeedbackMonitor(MAPPING, 3000.0)
    mon.sent(0, 0.0, 900.0)
    mon.decode(FB.frame_id, frame(0, 900), 5.0)
    assert mon.fault(0, 5.04) is None
    assert "missing (60 ms old, timeout 50 ms)" in mon.fault(0, 5.06)
    mon.decode(FB.frame_id, frame(0, 900, fault=2), 5.1)
    assert mon.fault(0, 5.1) == "driver ValveFeedback_MainBoom reports fault code 2"
    for k, t in enumerate((5.2, 5.24, 5.28, 5.32)):    # an open coil: 0 mA measured for 900 sent
        mon.decode(FB.frame_id, frame(0, 0), t)
        why = mon.fault(0, t)
        assert (why is None) == (t - 5.2 <= 0.1), (t, why)
    assert "measures 0 mA for -900 mA sent" in why
    assert not mon.decode(MAPPING.db.get_message_by_name("ValveCommand_MainBoom").frame_id, frame(), 6.0)
    assert mon.decode(FB.frame_id, b"\x00\x01", 6.0)          # a short frame is the driver's, and not used
    assert math.isfinite(mon.measured(0))


def test_feedback_on_some_valves_only_is_refused(tmp_path):
    (tmp_path / "crane.dbc").write_text((CONFIG / "crane.dbc").read_text())
    text = (CONFIG / "can_mapping_crane.yaml").read_text()
    cut = text.index("     feedback: {message: ValveFeedback_OuterBoom")
    end = text.index("}}", cut) + 2
    f = tmp_path / "m.yaml"
    f.write_text(text[:cut].rstrip().rstrip(",") + "}" + text[end:])
    with pytest.raises(ConfigError, match=r"valves\[1\]\.feedback.*every valve or for none"):
        load_mapping(f)
    f.write_text(text.replace("tolerance_ma: 300, mismatch_s", "tolerance: 300, mismatch_s", 1))
    with pytest.raises(ConfigError, match=r"valves\[0\]\.feedback\.tolerance.*unknown key"):
        load_mapping(f)
