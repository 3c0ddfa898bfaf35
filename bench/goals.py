"""The bench's goals: each figure of the node as a ratio to its floor in the same round,
round by round, the median of the rounds against the limit, and beside it the same
ratio to the baseline clone's node (``MCTRL_BENCH_BASELINE``) where one ran.

A ratio is only read within a round: the drivers ran side by side under the same load,
while the machine's own speed drifts 20-50 % between runs (docs/performance.md).
"""
from __future__ import annotations

import statistics
from typing import Callable, Dict, List, NamedTuple, Optional, Sequence

# The limits (docs/performance.md, "Goals"); report.py's tables hold their rows to these.
P99_VS_FLOOR = 1.0          # ROS 1 CtrlCmd -> wire p99 over the rospy floor's
P99_VS_RELAY = 1.2          # ... over the bare relay's
P50_VS_FLOOR = 1.0
CPU_VS_FLOOR = 1.1          # ROS 1 CPU over the rospy floor's
CPU_VS_TWIN = 1.8           # ... over the roscpp twin's
RSS_VS_FLOOR = 1.0
STARTUP_VS_FLOOR = 1.1      # process start -> first command obeyed
KEEPALIVE_MAX_MS = 110.0    # the longest keepalive gap beside two CPU hogs, either node
ROS2_CPU_VS_FLOOR = 1.2     # nobody on odom, over the rclpy floor's
ROS2_CPU_ODOM_VS_FLOOR = 1.25
ROS2_RSS_OVER_MIB = 10.0
ROS2_P99_VS_FLOOR = 1.1
ROS2_VS_ROS1_CPU = 1.5

#: One round's measure of one goal: the node's figure over the reference driver's, and
#: over the baseline node's (None without one).
Ratio = NamedTuple("Ratio", [("name", str), ("value", float), ("limit", float),
                             ("unit", str), ("base", Optional[float])])


class Goal(NamedTuple):
    """One goal over all rounds."""
    name: str
    values: List[float]          # one per round
    limit: float
    unit: str                    # "x" for a ratio, or the unit of an absolute figure
    base: List[float]            # node over the baseline clone's node, per round

    @property
    def value(self) -> float:
        return statistics.median(self.values)

    @property
    def passed(self) -> bool:
        return self.value <= self.limit


def ratio(a: float, b: float) -> float:
    return a / b if b else float("inf")


def paired(name: str, drivers: Dict[str, Dict], figure: Callable[[Dict], float], ref: str,
           limit: float) -> List[Ratio]:
    """``figure`` of the node over ``ref``'s in one round; [] when ``ref`` did not run."""
    if ref not in drivers:
        return []
    node = figure(drivers["node"])
    base = ratio(node, figure(drivers["base"])) if "base" in drivers else None
    return [Ratio(name, ratio(node, figure(drivers[ref])), limit, "x", base)]


def absolute(name: str, value: float, limit: float, unit: str) -> Ratio:
    """A figure held to a limit of its own (a keepalive gap in ms), not to a floor."""
    return Ratio(name, value, limit, unit, None)


def gather(rounds: Sequence[Sequence[Ratio]]) -> List[Goal]:
    """The rounds' ratios, goal by goal, in the first round's order."""
    out: Dict[str, Goal] = {}
    for one in rounds:
        for r in one:
            if r.name not in out:
                out[r.name] = Goal(r.name, [], r.limit, r.unit, [])
            out[r.name].values.append(r.value)
            if r.base is not None:
                out[r.name].base.append(r.base)
    return list(out.values())


def lines(goals: Sequence[Goal]) -> List[str]:
    """Each goal round by round, the median against its limit, pass or MISS, and the
    median over the baseline where one ran."""
    rounds = max((len(g.values) for g in goals), default=0)
    head = "{:<46}".format("goal") + "".join("{:>9}".format("round " + str(i + 1))
                                             for i in range(rounds))
    out = [head + "{:>10}{:>10}        {}".format("median", "limit", "vs baseline")]
    for g in goals:
        cells = "".join("{:>9}".format(number(v, g.unit)) for v in g.values)
        cells += " " * 9 * (rounds - len(g.values))
        base = number(statistics.median(g.base), "x") if g.base else ""
        out.append("{:<46}{}{:>10}{:>10}  {:<4}  {}".format(
            g.name, cells, number(g.value, g.unit), number(g.limit, g.unit),
            "pass" if g.passed else "MISS", base))
    return out


def number(v: float, unit: str) -> str:
    return "{:.2f}{}".format(v, unit) if unit == "x" else "{:.1f} {}".format(v, unit)


def records(goals: Sequence[Goal]) -> List[Dict]:
    """The goals as JSON records (bench-results/goals.json)."""
    return [{"goal": g.name, "rounds": g.values, "value": g.value, "limit": g.limit,
             "unit": g.unit, "pass": g.passed,
             "baseline": statistics.median(g.base) if g.base else None} for g in goals]


def from_records(recs: Sequence[Dict]) -> List[Goal]:
    """The goals of another bench's JSON (the ROS 1 part's, printed beside ROS 2's)."""
    return [Goal(r["goal"], list(r["rounds"]), r["limit"], r["unit"],
                 [] if r.get("baseline") is None else [r["baseline"]]) for r in recs]


# --- the goals of each generation (docs/performance.md, "Goals") -------------------------
def p99(d: Dict) -> float:
    return d["command"]["p99"]


def p50(d: Dict) -> float:
    return d["command"]["p50"]


def cpu(d: Dict) -> float:
    return d["cpu_percent"]


def rss(d: Dict) -> float:
    return d["rss_kib"]


def median_time(d: Dict) -> float:
    return d["p50"]


def ros1_round(rnd: Dict) -> List[Ratio]:
    """One ROS 1 round's ratios (``{"side": ..., "obeyed": ...}`` of ros1_bench.py)."""
    lat, load = rnd["side"]["latency"], rnd["side"]["cpu_10hz_cmd_50hz_fb"]
    out = (paired("ROS 1 CtrlCmd->wire p99 vs rospy floor", lat, p99, "floor", P99_VS_FLOOR) +
           paired("ROS 1 CtrlCmd->wire p99 vs bare relay", lat, p99, "relay", P99_VS_RELAY) +
           paired("ROS 1 CtrlCmd->wire p50 vs rospy floor", lat, p50, "floor", P50_VS_FLOOR) +
           paired("ROS 1 CPU 10/50 Hz vs rospy floor", load, cpu, "floor", CPU_VS_FLOOR) +
           paired("ROS 1 CPU 10/50 Hz vs roscpp twin", load, cpu, "twin", CPU_VS_TWIN) +
           paired("ROS 1 RSS vs rospy floor", rnd["side"]["cpu_line_rate_fb"], rss, "floor",
                  RSS_VS_FLOOR))
    obeyed = rnd.get("obeyed", {})
    if all(obeyed.get(k, {}).get("n") for k in ("node", "floor")):
        out += paired("ROS 1 start -> 1st command obeyed vs floor", obeyed, median_time,
                      "floor", STARTUP_VS_FLOOR)
    return out


def ros1_goals(r: Dict) -> List[Goal]:
    """The ROS 1 goals of ros1_bench.py's results: its rounds, and the keepalive."""
    return gather([ros1_round(rnd) for rnd in r["rounds"]] + [[absolute(
        "ROS 1 keepalive max beside 2 CPU hogs", r["keepalive_cpu_hog"]["max"] * 1e3,
        KEEPALIVE_MAX_MS, "ms")]])


def ros2_round(rnd: Dict, ros1_cpu: Optional[float]) -> List[Ratio]:
    """One ROS 2 round's ratios; ``ros1_cpu``, the ROS 1 node's median CPU at 10/50 Hz."""
    with_odom, without = rnd["cpu_10hz_cmd_50hz_fb"], rnd["cpu_10hz_cmd_50hz_fb_no_odom"]
    over_mib = (rss(with_odom["node"]) - rss(with_odom["floor"])) / 1024
    out = (paired("ROS 2 CPU 10/50 Hz vs rclpy floor", without, cpu, "floor",
                  ROS2_CPU_VS_FLOOR) +
           paired("ROS 2 CPU, odom subscribed, vs floor", with_odom, cpu, "floor",
                  ROS2_CPU_ODOM_VS_FLOOR) +
           [absolute("ROS 2 RSS over rclpy floor", over_mib, ROS2_RSS_OVER_MIB, "MiB")] +
           paired("ROS 2 CtrlCmd->wire p99 vs floor", rnd["latency"], p99, "floor",
                  ROS2_P99_VS_FLOOR))
    if ros1_cpu is not None:
        out.append(Ratio("ROS 2 node CPU vs ROS 1 node", ratio(cpu(with_odom["node"]), ros1_cpu),
                         ROS2_VS_ROS1_CPU, "x", None))
    return out


def ros2_goals(r: Dict, ros1: Optional[Dict]) -> List[Goal]:
    """The ROS 2 goals of ros2_bench.py's results (and the ROS 1 node of the same bench)."""
    ros1_cpu = None
    if ros1 is not None:
        ros1_cpu = statistics.median(cpu(rnd["side"]["cpu_10hz_cmd_50hz_fb"]["node"])
                                     for rnd in ros1["rounds"])
    return gather([ros2_round(rnd, ros1_cpu) for rnd in r["rounds"]] + [[absolute(
        "ROS 2 keepalive max beside 2 CPU hogs", r["ros2"]["keepalive_cpu_hog"]["max"] * 1e3,
        KEEPALIVE_MAX_MS, "ms")]])
