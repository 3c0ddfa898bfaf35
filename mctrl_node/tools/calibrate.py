"""``mctrl-tool calibrate PORT``: the guided part, on the floor in clear space.

No ROS here (a ``--reference`` topic is read by each generation's ``reference``
module). The robot drives by its own odometry, the same ``core.odometry`` the node uses
with the node's settings, and a person (or a pose topic) says what really happened:

- straight: a set distance, then the distance travelled: ``mm_per_count``, and from the
  counts per motor turn during the cruise, ``gear_ratio``;
- rotate: N turns in place, then the angle turned in all: ``wheel_separation_multiplier``;
- ``--umbmark``: squares clockwise and counter-clockwise, then where each stopped:
  the left/right diameter ratio and the effective track (``umbmark.py``).

Each step uses what the steps before it found.
"""
from __future__ import annotations

import math
from typing import Any, Callable, Dict, List, Optional, Tuple

from ..common.driver import geometry_of, make_drive, make_odometry
from ..core import chassis, kinematics, protocol
from ..core.kinematics import Geometry
from ..core.odometry import OdomState
from ..core.settings import Settings
from . import measure, noise, umbmark
from .report import INTERVAL, Report, interval_text
from .session import Aborted, Asker, Session

#: Slowing down before the goal (m/s^2, rad/s^2), the least speed, the heading hold gain.
DECEL = 0.4
ANGULAR_DECEL = 1.2
CREEP = 0.02
CREEP_TURN = 0.05
#: A move short of its goal that has not come this much nearer (m, rad) in this long
#: (s) stands still: a command below the chassis' deadband does not turn its wheels, so
#: the least speed is raised by this factor, up to the cruise.
PROGRESS = 1e-4
STALLED = 0.3
BOOST = 1.5
HEADING_GAIN = 2.0
#: Each command frame lives this long unless renewed (s): a stalled loop stops the robot.
FRAME_LIFE = 0.5
#: The cruise counts for the gear once it has lasted this long (s).
CRUISE_SETTLE = 0.5
#: A move that has not reached its goal after this many times its planned time stops.
OVERTIME = 3.0
#: The radius multipliers agree with the settings within this share (a diameter ratio
#: of 0.2 % already bends a 4 m square by centimetres).
RADIUS_AGREES = 0.0005
#: Measured variances are not "differences" from the settings within this share: the
#: defaults are guesses, and a variance from 30 runs is no finer than a fifth.
NOISE_AGREES = 0.2
#: The squares' turns, rad: clockwise (right turns) and counter-clockwise.
QUARTER = math.pi / 2.0

Reference = Callable[[], Tuple[float, float, float]]


class OdometryDriver:
    """Drives by the chassis' own odometry through the session: straight lines and
    turns in place, each ending at rest; counts what the wheels did."""

    def __init__(self, session: Session, settings: Settings, speed: float,
                 turn_rate: float) -> None:
        self.session = session
        self.s = settings
        self.speed = speed
        self.turn_rate = turn_rate
        self.drive = make_drive(settings)
        self.drive.cmd_timeout = 0.0        # each frame's life is capped by the session
        self._seen = 0.0
        self.state: Optional[OdomState] = None
        self.heading = 0.0               # unwrapped
        self.set_geometry(geometry_of(settings))
        self.steps: List[Tuple[float, float]] = []
        #: (t, a100 rpm, a101 rpm) of each frame sent at cruising speed (not slowing)
        self.cruise: List[Tuple[float, int, int]] = []

    def set_geometry(self, geo: Geometry) -> None:
        """Count with ``geo`` from the next frame on (the robot at rest: the pose goes on
        from where it is, the heading too)."""
        self.geo = geo
        self.drive.geometry = geo
        self.odo = make_odometry(self.s, geo)
        last = self.session.since(self._seen)[-1:]
        if last and self.state is not None:       # the newest frame is the new origin
            self.odo.update(last[0].counts, last[0].t)
            self.odo.x, self.odo.y, self.odo.theta = self.pose()
            self._seen = last[0].t
            self.state = self.odo.state()

    def update(self) -> None:
        """Feed the odometry every sample it has not seen; count each frame's travel."""
        for sample in self.session.since(self._seen):
            if sample.t <= self._seen:
                continue
            self._seen = sample.t
            before = self.state
            state = self.odo.update(sample.counts, sample.t)
            if state is None:
                continue
            if before is not None:
                self.steps.append(self.odo.step)   # as the node's odometry counted it
                self.heading += kinematics.wrap(state.theta - before.theta)
            self.state = state

    def command(self, v: float, w: float) -> None:
        now = self.session.clock()
        self.drive.set_body_velocity(v, w, now)
        frame = self.drive.frame(now, 0.0)
        self.session.send(frame, FRAME_LIFE)
        if v >= self.speed:
            sent = protocol.decode_command(frame)
            self.cruise.append((now, sent.left_rpm, sent.right_rpm))

    def settle(self) -> None:
        """Stop and wait until every wheel is still; the odometry then is final."""
        self.session.halt(3.0)
        self.update()

    def start(self) -> None:
        """Wait for the odometry to have a first frame."""
        self.session.wait(2.0, self._started)
        if self.state is None:
            raise Aborted("no feedback from the controller: check the power and the cable")

    def _started(self) -> bool:
        self.update()
        return self.state is not None

    def straight(self, distance: float) -> float:
        """Drive ``distance`` m along the start heading by odometry (below zero:
        backwards, the heading kept); the travel along it, signed."""
        self.cruise.clear()
        self.update()
        x0, y0, h0 = self.pose()
        sign = -1.0 if distance < 0 else 1.0

        def along() -> float:              # the way it drives
            x, y, _ = self.pose()
            return sign * ((x - x0) * math.cos(h0) + (y - y0) * math.sin(h0))

        def step(left: float, boost: float) -> Tuple[float, float]:
            err = kinematics.wrap(self.pose()[2] - h0)
            v = min(self.speed, max(CREEP * boost, math.sqrt(2.0 * DECEL * left)))
            return sign * v, -HEADING_GAIN * err
        self._go(lambda: abs(distance) - along(), step, abs(distance) / self.speed,
                 "the straight run did not reach {:.2f} m".format(distance))
        return sign * along()

    def pose(self) -> Tuple[float, float, float]:
        """The odometry's pose now (after ``start()``)."""
        st = self.state
        assert st is not None
        return st.x, st.y, st.theta

    def turn(self, angle: float) -> float:
        """Turn in place by ``angle`` rad (positive: left) by odometry; the angle turned."""
        self.update()
        h0 = self.heading
        sign = 1.0 if angle >= 0 else -1.0

        def step(left: float, boost: float) -> Tuple[float, float]:
            w = min(self.turn_rate, max(CREEP_TURN * boost,
                                        math.sqrt(2.0 * ANGULAR_DECEL * left)))
            return 0.0, sign * w
        self._go(lambda: abs(angle) - sign * (self.heading - h0), step,
                 abs(angle) / self.turn_rate,
                 "the turn did not reach {:.0f} deg".format(math.degrees(angle)))
        return self.heading - h0

    def _go(self, remaining: Callable[[], float],
            step: Callable[[float, float], Tuple[float, float]], planned: float,
            failure: str) -> None:
        """The one drive-by-odometry loop: ``step(left, boost)``'s (v, w) while
        ``remaining()`` is above zero, then at rest; Aborted(``failure``) after
        ``OVERTIME`` times the ``planned`` seconds (and two more)."""
        now = self.session.clock()
        until = now + OVERTIME * (planned + 2.0)
        creep = Creep(now)
        while True:
            self.update()
            left = remaining()
            if left <= 0.0:
                break
            now = self.session.clock()
            if now > until:
                raise Aborted(failure)
            self.command(*step(left, creep.boost(left, now)))
            self.session.wait(0.02)
        self.settle()

    def counts_per_turn(self) -> Optional[float]:
        """Counts per motor turn over the cruise of the last straight run (from
        ``CRUISE_SETTLE`` after it began to where it began to slow): each wheel's
        count speed (``measure.slopes``, frames read late left out) against the mean speed
        commanded meanwhile; None if it was too short."""
        if not self.cruise:
            return None
        since, until = self.cruise[0][0] + CRUISE_SETTLE, self.cruise[-1][0]
        sent = [c for c in self.cruise if c[0] >= since]
        got = [g for g in self.session.since(since) if g.t <= until]
        if len(sent) < 5 or len(got) < 5:
            return None
        speeds = measure.slopes(got)[0]           # counts/s per wheel
        rpm_s = [0.0, 0.0]          # commanded RPM x seconds per address over those frames
        span = 0.0
        for (t, a, b), nxt in zip(sent, sent[1:] + [(until, 0, 0)]):
            dt = max(0.0, min(nxt[0], got[-1].t) - max(t, got[0].t))
            rpm_s[0] += abs(a) * dt
            rpm_s[1] += abs(b) * dt
            span += dt
        if min(rpm_s) <= 0:
            return None
        return sum(abs(speeds[w]) * 60.0 * span / rpm_s[chassis.SIDE_OF[w]]
                   for w in range(4)) / 4.0


class Creep:
    """How much a move's least speed is raised: more each ``STALLED`` s the robot stands
    short of its goal (a command below the deadband does not turn the wheels, and the
    slow-down would end in one)."""

    def __init__(self, now: float) -> None:
        self._factor = 1.0
        self._best = float("inf")
        self._since = now

    def boost(self, left: float, now: float) -> float:
        """The factor for the command that ``left`` remains of the goal at ``now``."""
        if left < self._best - PROGRESS:
            self._best, self._since = left, now
        elif now - self._since > STALLED:
            self._factor *= BOOST
            self._since = now
        return self._factor


class Calibration:
    """The guided steps in order, each using what the ones before found."""

    def __init__(self, driver: OdometryDriver, asker: Asker, report: Report,
                 reference: Optional[Reference] = None) -> None:
        self.driver = driver
        self.asker = asker
        self.report = report
        self.reference = reference

    def where(self) -> Tuple[float, float, float]:
        assert self.reference is not None
        return self.reference()

    def straight(self, distance: float) -> None:
        d = self.driver
        start = self.where() if self.reference else None
        counted = d.straight(distance)
        if start is not None:
            end = self.where()
            true = math.hypot(end[0] - start[0], end[1] - start[1])
        else:
            true = self.asker.number("Distance the robot actually travelled from its start "
                                     "point", "m")
        if true <= 0 or counted <= 0:
            raise Aborted("the straight run needs a distance > 0")
        geo = d.geo
        mm = geo.mm_per_count * true / counted
        self.report.found("mm_per_count", round(mm, 5))
        cpr = d.counts_per_turn()
        gear = geo.gear_ratio
        if cpr:
            gear = kinematics.gear_ratio_from(cpr, geo.wheel_diameter, mm)
            self.report.found("gear_ratio", round(gear, 3))
            self.report.measured["counts_per_motor_rev"] = round(cpr, 3)
        d.set_geometry(geo._replace(mm_per_count=mm, gear_ratio=gear))
        self.asker.say("straight: {:.3f} m counted, {:.3f} m travelled".format(counted, true))

    def turned(self, turns: float, question: str) -> Tuple[float, float]:
        """Turn in place by ``turns``: (the angle counted, the angle the reference or
        the person, asked ``question``, says it turned), rad."""
        start = self.where() if self.reference else None
        counted = self.driver.turn(turns * 2.0 * math.pi)
        if start is not None:
            return counted, self.where()[2] - start[2]
        return counted, math.radians(self.asker.number(question, "deg"))

    def rotate(self, turns: float) -> None:
        d = self.driver
        counted, true = self.turned(turns, "Angle the robot actually turned in all ({:g} "
                                    "turns = {:g})".format(turns, turns * 360.0))
        if true == 0:
            raise Aborted("the rotation needs an angle other than 0")
        mult = d.geo.wheel_separation_multiplier * counted / true
        self.report.found("wheel_separation_multiplier", round(mult, 4))
        d.set_geometry(d.geo._replace(wheel_separation_multiplier=mult))
        self.asker.say("rotate: {:.1f} deg counted, {:.1f} deg turned".format(
            math.degrees(counted), math.degrees(true)))

    def square(self, size: float, direction: float, name: str) -> umbmark.Run:
        """One UMBmark square (``direction`` -1 clockwise, +1 counter-clockwise), named
        ``name`` in its questions."""
        d = self.driver
        d.update()
        d.steps.clear()
        start = self.where() if self.reference else None
        for _ in range(4):
            d.straight(size)
            d.turn(direction * QUARTER)
        steps = list(d.steps)       # the odometry's: the radius multipliers applied
        if start is not None:
            x, y, _ = self.where()
            dx, dy = x - start[0], y - start[1]
            c, s = math.cos(start[2]), math.sin(start[2])
            return umbmark.Run(steps, (dx * c + dy * s, -dx * s + dy * c))
        ends = (self.asker.number(name + ": where the robot stopped, forward of the "
                                  "start point along the start heading, x", "m"),
                self.asker.number(name + ": where the robot stopped, left of the "
                                  "start point, y", "m"))
        return umbmark.Run(steps, ends)

    def umbmark(self, size: float, runs: int, pause: float) -> None:
        done: List[umbmark.Run] = []
        total = 2 * runs
        for direction, name in ((-1.0, "clockwise"), (1.0, "counter-clockwise")):
            for _ in range(runs):
                if done and pause > 0:
                    self.asker.say("the next square starts in {:g} s: put the robot back on "
                                   "the start mark, facing the same way".format(pause))
                    self.driver.session.wait(pause)
                run_name = "run {} of {} ({})".format(len(done) + 1, total, name)
                self.asker.say(run_name + ": a {:g} m square".format(size))
                done.append(self.square(size, direction, run_name))
        geo = self.driver.geo
        errors = umbmark.solve(done, geo.track)
        before, after = square_errors(done, geo.track, errors)
        e_max = umbmark.e_max(before[:runs], before[runs:])     # clockwise ones first
        self.report.data["umbmark"] = squares_drawn(
            done, before, after, runs, size, (e_max, umbmark.e_max(after[:runs], after[runs:])))
        self.report.measured.update(umbmark_e_max_m=round(e_max, 4),
                                    diameter_ratio=round(errors.e_d, 5),
                                    track_ratio=round(errors.e_b, 5))
        left = geo.left_radius_multiplier * errors.left
        right = geo.right_radius_multiplier * errors.right
        mult = geo.wheel_separation_multiplier * errors.e_b
        self.report.found("left_wheel_radius_multiplier", round(left, 5), RADIUS_AGREES)
        self.report.found("right_wheel_radius_multiplier", round(right, 5), RADIUS_AGREES)
        self.report.found("wheel_separation_multiplier", round(mult, 4))
        self.driver.set_geometry(geo._replace(left_radius_multiplier=left,
                                              right_radius_multiplier=right,
                                              wheel_separation_multiplier=mult))
        self.asker.say("umbmark: E_max,syst {:.3f} m; right/left diameter {:.4f}, track "
                       "x{:.4f}".format(e_max, errors.e_d, errors.e_b))

    def random_errors(self, count: int, distance: float, turns: float) -> None:
        """The odometry's random errors: ``count`` runs of ``distance`` m there and back
        in reverse, whose end point and heading are measured (no turn: a half turn's
        errors would swamp the travel's), and ``count`` turns in place of ``turns`` and
        back, the heading measured after each way (one measurement a turn bounds the
        turn's variance only to a factor of two in 30 runs); the two variances by
        maximum likelihood (``noise``), with their intervals and AMCL's alphas."""
        done = [self._noise_run(k, count, distance) for k in range(count)]
        for k in range(count):
            done += self._noise_turn(k, count, turns)
        track = self.driver.geo.track
        travel, turn = noise.estimate(done, track)
        for name, est in (("odom_travel_variance", travel), ("odom_turn_variance", turn)):
            self.report.found(name, float("{:.3g}".format(est.value)), NOISE_AGREES)
            self.report.measured[name + INTERVAL] = [est.low, est.high]
        self.report.measured["noise_runs"] = len(done)
        share = noise.heading_share(done, track, travel, turn)
        self.report.measured["noise_heading_share"] = round(share, 4)
        self.asker.say("noise: each heading the runs counted was {:+.1%} off, the same way "
                       "each time (the track's calibration; wheel_separation_multiplier "
                       "x{:.4f} would take it): left out of the variances".format(
                           share, 1.0 / (1.0 + share)))
        self.report.data["noise"] = noise_drawn(done, track, travel.value, turn.value, share)
        alphas = [round(a, 4) for a in noise.amcl_alphas(travel.value, turn.value, track)]
        self.report.measured["amcl_alpha1_4"] = alphas
        self.asker.say("noise: travel {:.3g} m^2/m (95 % {}), turn {:.3g} rad^2/rad (95 % {}) "
                       "from {} runs; nav2 AMCL alpha1-alpha4 {}".format(
                           travel.value, interval_text(travel.low, travel.high),
                           turn.value, interval_text(turn.low, turn.high), len(done), alphas))

    def _noise_run(self, k: int, count: int, distance: float) -> noise.Run:
        d = self.driver
        self.asker.say("noise run {} of {}: {:g} m out and back".format(k + 1, count, distance))
        d.update()
        d.steps.clear()
        start = self.where() if self.reference else None
        d.straight(distance)
        d.straight(-distance)
        odo = umbmark.replay(d.steps, d.geo.track, umbmark.Errors(1.0, 1.0))
        counted = noise.counted_turn(d.steps, d.geo.track)
        if start is not None:
            x, y, th = self.where()
            dx, dy = x - start[0], y - start[1]
            c, s = math.cos(start[2]), math.sin(start[2])
            end = (dx * c + dy * s, -dx * s + dy * c, th - start[2])
        else:
            faces = math.radians(self.asker.number(
                "noise run {}: which way the robot faces now, from its start heading "
                "(left positive)".format(k + 1), "deg"))
            end = (self.asker.number("noise run {}: where the robot stopped, forward of its "
                                     "start point along the start heading, x".format(k + 1),
                                     "m"),
                   self.asker.number("noise run {}: where the robot stopped, left of its "
                                     "start point, y".format(k + 1), "m"), faces)
        turned = end[2] - counted
        return noise.Run(list(d.steps), (end[0] - odo[0], end[1] - odo[1],
                                         kinematics.wrap(turned)),
                         (noise.X, noise.Y, noise.YAW))

    def _noise_turn(self, k: int, count: int, turns: float) -> List[noise.Run]:
        """One turn in place and back: a run for each way (its errors are its own)."""
        d = self.driver
        self.asker.say("noise turn {} of {}: {:g} turn(s) in place and back".format(
            k + 1, count, turns))
        out = []
        for sign, way in ((1.0, "left"), (-1.0, "back")):
            d.update()
            d.steps.clear()
            counted, true = self.turned(sign * turns, "noise turn {}, {}: angle the robot "
                                        "actually turned".format(k + 1, way))
            out.append(noise.Run(list(d.steps), (true - counted,), (noise.YAW,)))
        return out


Point = Tuple[float, float]


def square_errors(done: List[umbmark.Run], track: float, errors: umbmark.Errors
                  ) -> Tuple[List[Point], List[Point]]:
    """Each square's end error (where it really stopped less where the odometry said):
    as it was driven, and replayed with the correction ``errors``."""
    out: Tuple[List[Point], List[Point]] = ([], [])
    for run in done:
        for kept, errs in zip(out, (umbmark.Errors(1.0, 1.0), errors)):
            odo = umbmark.replay(run.steps, track, errs)
            kept.append((run.end[0] - odo[0], run.end[1] - odo[1]))
    return out


def squares_drawn(done: List[umbmark.Run], before: List[Point], after: List[Point],
                  runs: int, size: float, e_max: Point) -> Dict[str, Any]:
    """The squares as the report draws them (``square_errors``'s, clockwise runs first),
    with E_max,syst before and after the correction."""
    rows = [{"direction": "cw" if k < runs else "ccw", "end": [round(v, 5) for v in run.end],
             "before": [round(v, 5) for v in b], "after": [round(v, 5) for v in a]}
            for k, (run, b, a) in enumerate(zip(done, before, after))]
    return {"size": size, "runs": rows, "e_max_before": round(e_max[0], 5),
            "e_max_after": round(e_max[1], 5)}


def noise_drawn(done: List[noise.Run], track: float, travel: float, turn: float,
                share: float) -> Dict[str, Any]:
    """The noise runs as the report draws them: each out-and-back run's x/y end error
    with the model's covariance of it, and each turn's heading error less the share
    every turn erred by alike, with the model's variance of it."""
    runs, turns = [], []
    for run in done:
        cov = noise.predicted(run, track, travel, turn)
        if list(run.observed[:2]) == [noise.X, noise.Y]:
            runs.append({"error": [round(e, 6) for e in run.error[:2]],
                         "cov": [[float(cov[i][j]) for j in (0, 1)] for i in (0, 1)]})
        elif list(run.observed) == [noise.YAW]:
            systematic = share * noise.counted_turn(run.steps, track)
            turns.append({"residual": round(run.error[0] - systematic, 6),
                          "variance": float(cov[0][0])})
    return {"runs": runs, "turns": turns}
