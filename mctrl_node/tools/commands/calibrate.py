"""``mctrl-tool calibrate``: the odometry calibrated on the floor (docs/commissioning.md)."""
from __future__ import annotations

import argparse
from types import ModuleType
from typing import TYPE_CHECKING, Any, Callable, Optional, TextIO

from ..cli import EPILOG, ToolError, above_zero, measuring_parent, port_parent

if TYPE_CHECKING:
    from ..calibrate import Reference

HELP = "calibrate the odometry on the floor, in clear space"


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    ca = sub.add_parser("calibrate", help=HELP, parents=[port_parent(), parameters,
                                                         measuring_parent()],
                        description=HELP + " (docs/commissioning.md). " + EPILOG)
    real, count = above_zero(float), above_zero(int)
    ca.add_argument("--distance", type=real, default=2.0, help="straight run, m (%(default)s)")
    ca.add_argument("--turns", type=real, default=3.0, help="turns in place (%(default)s)")
    ca.add_argument("--umbmark", action="store_true", help="also drive UMBmark squares")
    ca.add_argument("--runs", type=count, default=5, help="squares each way (%(default)s)")
    ca.add_argument("--size", type=real, default=4.0, help="the square's side, m (%(default)s)")
    ca.add_argument("--pause", type=float, default=5.0, help="s between squares, to put the "
                    "robot back on its mark (%(default)s)")
    ca.add_argument("--noise", type=int, default=0, metavar="RUNS",
                    help="also measure the odometry's random errors: RUNS out-and-back runs "
                    "and RUNS turns in place (30 for a variance within a fifth)")
    ca.add_argument("--noise-distance", type=real, default=1.0,
                    help="each way of a noise run, m (%(default)s)")
    ca.add_argument("--noise-turns", type=real, default=1.0,
                    help="turns of a noise turn (%(default)s)")
    ca.add_argument("--speed", type=real, default=0.3, help="m/s (%(default)s)")
    ca.add_argument("--turn-rate", type=real, default=0.6, help="rad/s (%(default)s)")
    ca.add_argument("--reference", metavar="TOPIC", help="a pose topic (nav_msgs/Odometry or "
                    "geometry_msgs/PoseStamped) instead of a person's answers")
    ca.set_defaults(fn=run)


def run(args: argparse.Namespace, out: TextIO) -> int:
    """The guided part, on the floor."""
    from ..calibrate import Calibration, OdometryDriver
    from ..measured import measured_run
    from ..report import Report
    from ..session import Aborted, Asker, Session

    def procedure(session: Session, asker: Asker, report: Report) -> None:
        reference = (None if args.reference is None else
                     pose_reference(args.reference, args.reference_side))
        driver = OdometryDriver(session, report.settings, args.speed, args.turn_rate)
        driver.start()
        steps = "drive {:g} m ahead, turn in place {:g} times".format(args.distance,
                                                                        args.turns)
        if args.umbmark:
            steps += ", and drive {} squares of {:g} m".format(2 * args.runs, args.size)
        if args.noise > 0:
            steps += ", then {} runs of {:g} m out and back and {} turns".format(
                args.noise, args.noise_distance, args.noise)
        if not args.yes and not asker.yes("The robot will {} by its odometry: is the "
                                          "space around it clear?".format(steps)):
            raise Aborted("the space is not clear: nothing moved")
        cal = Calibration(driver, asker, report, reference)
        cal.straight(args.distance)
        cal.rotate(args.turns)
        if args.umbmark:
            cal.umbmark(args.size, args.runs, args.pause)
        if args.noise > 0:
            cal.random_errors(args.noise, args.noise_distance, args.noise_turns)
    return measured_run(args, out, "calibrate", procedure)


def pose_reference(topic: str, side: Optional[Callable[[], ModuleType]]) -> "Reference":
    """The pose topic's reader of the ROS the environment names."""
    if side is None:
        raise ToolError("--reference needs ROS: run scripts/mctrl-tool")
    try:
        return side().pose_reference(topic)
    except (RuntimeError, ValueError) as err:
        raise ToolError(str(err)) from None
