"""The start-up's sentences and checks, without ROS."""
from __future__ import annotations

from mctrl_node.common import startup
from mctrl_node.core.settings import make_settings


def test_settings_warnings_name_what_is_unusual() -> None:
    s = make_settings({"cmd_timeout": 0, "rate": 1.0}, {})
    text = " ".join(startup.settings_warnings(s))
    assert "timeout is OFF" in text and "below 2 Hz" in text
    assert startup.settings_warnings(make_settings({}, {})) == []


def test_a_file_setting_the_old_diagonals_still_loads_and_is_told_their_meaning() -> None:
    old = make_settings({"pose_covariance_diagonal": [0.01, 0.01, 99.0, 99.0, 99.0, 0.1]}, {})
    (line,) = startup.settings_warnings(old)
    assert "~pose_covariance_diagonal: odom takes only the z, roll and pitch" in line
    assert "~odom_travel_variance" in line and "twist" not in line.split(":")[0]


def test_a_description_is_checked_against_the_odometrys_geometry() -> None:
    from mctrl_node.core import description
    from mctrl_node.core.settings import Settings
    s = Settings()
    assert startup.description_warning(description.urdf(s), s) is None
    wide = startup.description_warning(description.urdf(Settings(wheel_diameter=0.3)), s)
    assert wide.count("0.300 m across, ~wheel_diameter is 0.260 m") == 4
    assert "\n" not in wide and "mctrl-tool urdf" in wide
    assert "is not XML" in startup.description_warning("<robot", s)
