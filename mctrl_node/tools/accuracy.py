"""How exact each number ``commission`` and ``calibrate`` find is, and its unit: the
report's values table says them beside each value. docs/commissioning.md's table "What
each number means, and how exact it is" says the same words (a test holds them equal).
No ROS here.
"""
from __future__ import annotations

import dataclasses
from typing import Dict, Optional

from ..core.settings import Settings

#: How exact, on the emulated chassis, by the docs table's first column (a name, or a
#: name and the tool that measured it).
HOW_EXACT: Dict[str, str] = {
    "feedback_hz": "within 2 %",
    "feedback_length_bytes": "exact",
    "watchdog_s": "within one feedback period",
    "counts_per_motor_rev": "within 0.5 %",
    "gear_ratio (commission)": "as the counts",
    "left_dir, right_dir, swap_sides": "exact, if the answers are",
    "deadband_rpm": "within 5 RPM",
    "max_rpm": "within 3 %",
    "step_s": "within one feedback period",
    "mm_per_count": "as the tape measure (1 cm in 2 m is 0.5 %)",
    "gear_ratio (calibrate)": "within 0.5 %",
    "wheel_separation_multiplier": "within 2 % (5 degrees in 1080 is 0.5 %)",
    "radius multipliers": "ratio within 0.3 %",
    "umbmark_e_max_m": "as the end points measured",
    "odom_travel_variance, odom_turn_variance": "its 95 % interval (30 runs: within a "
                                                "factor of 1.5)",
}
#: Names that share a row of the table.
ROW_OF = {"left_dir": "left_dir, right_dir, swap_sides",
          "right_dir": "left_dir, right_dir, swap_sides",
          "swap_sides": "left_dir, right_dir, swap_sides",
          "left_wheel_radius_multiplier": "radius multipliers",
          "right_wheel_radius_multiplier": "radius multipliers",
          "diameter_ratio": "radius multipliers", "track_ratio": "radius multipliers",
          "odom_travel_variance": "odom_travel_variance, odom_turn_variance",
          "odom_turn_variance": "odom_travel_variance, odom_turn_variance"}
#: Units of what is measured but is no parameter (a parameter's is its setting's).
MEASURED_UNITS = {"feedback_hz": "Hz", "checksum_errors": "frames", "watchdog_s": "s",
                  "deadband_rpm": "RPM", "max_rpm": "RPM", "step_s": "s",
                  "counts_per_motor_rev": "counts/motor turn", "umbmark_e_max_m": "m",
                  "noise_runs": "runs", "noise_heading_share": "of the angle counted"}
_UNITS = {f.name: f.metadata.get("unit", "") for f in dataclasses.fields(Settings)}


def how_exact(name: str, tool: str) -> Optional[str]:
    """The table's words for ``name`` as ``tool`` measures it; None where it has none."""
    for key in ("{} ({})".format(name, tool), name, ROW_OF.get(name, "")):
        if key in HOW_EXACT:
            return HOW_EXACT[key]
    return None


def unit(name: str) -> str:
    return MEASURED_UNITS.get(name) or _UNITS.get(name, "")
