"""The benchmark's table: every figure of the node against the lean floor and the C++
twin measured in the same run, with the targets and the ratios."""
from __future__ import annotations

from typing import Dict, List, Optional, Tuple

from goals import (
    CPU_VS_FLOOR,
    CPU_VS_TWIN,
    KEEPALIVE_MAX_MS,
    P99_VS_FLOOR,
    ROS2_CPU_ODOM_VS_FLOOR,
    ROS2_CPU_VS_FLOOR,
    ROS2_P99_VS_FLOOR,
    ROS2_RSS_OVER_MIB,
    RSS_VS_FLOOR,
    ratio,
)

Row = Tuple[str, str, str, str, Optional[bool]]


def ms(s: Dict[str, float]) -> str:
    return "p50 {:.2f} / p99 {:.2f} / max {:.2f} ms".format(
        s["p50"] * 1e3, s["p99"] * 1e3, s["max"] * 1e3)


def others(values: Dict[str, str]) -> str:
    return "; ".join("{} {}".format(k, v) for k, v in values.items() if k != "node")


def latency_rows(lat: Dict[str, Dict]) -> List[Row]:
    rows: List[Row] = []
    for kind in ("command", "feedback"):
        node = lat["node"][kind]
        floor = lat["floor"][kind]
        rows.append(("{} latency".format(kind), "node " + ms(node),
                     others({k: ms(v[kind]) for k, v in lat.items() if kind in v}),
                     "p99 <= {:g}x floor ({:.2f}x)".format(P99_VS_FLOOR,
                                                           ratio(node["p99"], floor["p99"])),
                     node["p99"] <= P99_VS_FLOOR * floor["p99"]))
    return rows


def baseline_rows(lat: Dict[str, Dict], cpus: Dict[str, Dict[str, Dict]]) -> List[Row]:
    """This clone's node against the baseline clone's, paired in the same run (present
    when MCTRL_BENCH_BASELINE named one): the cost of a change. No goal: read the ratio
    against the run-to-run drift of node/floor."""
    return pair_rows(lat, cpus, "base", "baseline")


def pair_rows(lat: Dict[str, Dict], cpus: Dict[str, Dict[str, Dict]], other: str,
              label: str, who: str = "node") -> List[Row]:
    """``who`` against the driver ``other`` of the same run: latencies and CPU."""
    if other not in lat:
        return []
    rows: List[Row] = []
    for kind in ("command", "feedback"):
        mine, theirs = lat[who][kind], lat[other][kind]
        rows.append(("{} latency vs {}".format(kind, label), who + " " + ms(mine),
                     other + " " + ms(theirs), "p50 {:.2f}x, p99 {:.2f}x".format(
                         ratio(mine["p50"], theirs["p50"]), ratio(mine["p99"], theirs["p99"])),
                     None))
    for name, cpu in cpus.items():
        mine, theirs = cpu[who]["cpu_percent"], cpu[other]["cpu_percent"]
        rows.append(("CPU vs {}, {}".format(label, name), "{} {:.2f} %".format(who, mine),
                     "{} {:.2f} %".format(other, theirs), "{:.2f}x".format(ratio(mine, theirs)),
                     None))
    return rows


def cpu_rows(name: str, cpu: Dict[str, Dict]) -> List[Row]:
    node, floor = cpu["node"]["cpu_percent"], cpu["floor"]["cpu_percent"]
    rows: List[Row] = [("CPU, " + name, "node {:.2f} %".format(node),
                        others({k: "{:.2f} %".format(v["cpu_percent"]) for k, v in cpu.items()}),
                        "<= {:g}x floor ({:.2f}x)".format(CPU_VS_FLOOR, ratio(node, floor)),
                        node <= CPU_VS_FLOOR * floor)]
    if "twin" in cpu:
        twin = cpu["twin"]["cpu_percent"]
        rows.append(("CPU vs the C++ twin, " + name, "node {:.2f} %".format(node),
                     "twin {:.2f} %".format(twin),
                     "<= {:g}x twin ({:.2f}x)".format(CPU_VS_TWIN, ratio(node, twin)),
                     node <= CPU_VS_TWIN * twin))
    rows.append(("wakeups/s, " + name, "node {:.0f}".format(cpu["node"]["wakeups_per_s"]),
                 others({k: "{:.0f}".format(v["wakeups_per_s"]) for k, v in cpu.items()}),
                 "", None))
    return rows


def odom_row(on: Dict[str, Dict], off: Dict[str, Dict], fps: float = 50.0) -> Row:
    """What one subscriber on odom costs the node and the floor (both publish it): the
    same load with and without one on each driver's odom, two windows of one run."""
    def extra(who: str) -> str:
        d = on[who]["cpu_percent"] - off[who]["cpu_percent"]
        return "{} +{:.2f} % = {:.0f} us/frame".format(who, d, d / 100.0 / fps * 1e6)
    return ("odom topic, one subscriber", extra("node"), extra("floor") + "; node/floor "
            "{:.2f}x with it, {:.2f}x without".format(
                ratio(on["node"]["cpu_percent"], on["floor"]["cpu_percent"]),
                ratio(off["node"]["cpu_percent"], off["floor"]["cpu_percent"])), "", None)


def threads_line(cpu: Dict[str, Dict], who: str, names: Dict[str, str]) -> str:
    parts = []
    for tid, comm, share, wakeups in cpu[who]["threads"]:
        if share >= 0.005 or wakeups >= 1:
            parts.append("{} {:.2f} % {:.0f}/s".format(names.get(tid, comm), share, wakeups))
    return "{} threads (CPU % of a core, wakeups/s): {}".format(who, ", ".join(parts))


def gil_line(gil: Dict, label: str) -> str:
    """What held the node's GIL at 10/50 Hz, thread by thread and within each thread the
    modules above 0.05 %: a command's chance of waiting behind each."""
    head = "node GIL held at 10/50 Hz, {} (% of the time)".format(label)
    if "why" in gil:
        return head + ": not sampled, " + gil["why"]
    total = sum(causes["all"] for causes in gil["shares"].values())
    parts = []
    for thread, causes in gil["shares"].items():
        inner = ", ".join("{} {:.2f}".format(why, share) for why, share in causes.items()
                          if why != "all" and share >= 0.05)
        parts.append("{} {:.2f} %{}".format(thread, causes["all"],
                                             " ({})".format(inner) if inner else ""))
    return "{}: all {:.2f} %; {}".format(head, total, "; ".join(parts))


def frame_path_rows(path: Dict[str, Dict[str, float]]) -> List[Row]:
    """The node's Python per frame, in process (bench/frame_path.py), and against the
    baseline clone's."""
    if "node" not in path:
        return []
    node = path["node"]
    rows: List[Row] = [("frame path, in process", "node {:.1f} us best / {:.1f} median".format(
        node["best_us"], node["median_us"]), "publishers that send nothing", "", None)]
    if "base" in path:
        base = path["base"]
        rows.append(("frame path vs baseline", "node {:.1f} us".format(node["best_us"]),
                     "base {:.1f} us".format(base["best_us"]),
                     "{:.2f}x".format(ratio(node["best_us"], base["best_us"])), None))
    return rows


def table(r: Dict) -> List[str]:
    side = r["side"]
    rss = side["cpu_line_rate_fb"]
    start = r["startup"]
    rows: List[Row] = [
        ("parse rate (1 core)", "{:,.0f} frames/s = {:,.0f}x line".format(
            r["parser"]["parse_fps"], r["parser"]["parse_vs_line"]), "line 221.5 frames/s",
         ">= 1000x", r["parser"]["parse_vs_line"] >= 1000),
    ]
    rows += frame_path_rows(r.get("frame_path", {}))
    rows += latency_rows(side["latency"])
    rows += cpu_rows("10 Hz cmd + 50 Hz fb", side["cpu_10hz_cmd_50hz_fb"])
    rows += cpu_rows("line-rate fb (221/s)", side["cpu_line_rate_fb"])
    if "cpu_10hz_cmd_50hz_fb_no_odom" in side:
        rows += cpu_rows("10/50 Hz, odom unsubscribed", side["cpu_10hz_cmd_50hz_fb_no_odom"])[:1]
        rows.append(odom_row(side["cpu_10hz_cmd_50hz_fb"], side["cpu_10hz_cmd_50hz_fb_no_odom"]))
    rows.append(("RSS after the run", "node {:.1f} MiB".format(rss["node"]["rss_kib"] / 1024),
                 others({k: "{:.1f} MiB".format(v["rss_kib"] / 1024) for k, v in rss.items()}),
                 "<= {:g}x floor".format(RSS_VS_FLOOR),
                 rss["node"]["rss_kib"] <= RSS_VS_FLOOR * rss["floor"]["rss_kib"]))
    for key, label in (("keepalive_idle", "idle"), ("keepalive_cpu_hog", "beside 2 CPU hogs")):
        k = r[key]
        rows.append(("keepalive gap, " + label, ms(k), "meter " + str(k["meter_priority"]),
                     "max <= {:g} ms".format(KEEPALIVE_MAX_MS),
                     k["max"] * 1e3 <= KEEPALIVE_MAX_MS))
    rows.append(("start-up, rosrun -> 1st frame", "p50 {:.2f} s / max {:.2f} s".format(
        start["node"]["p50"], start["node"]["max"]),
        "rosrun trivial tool p50 {:.2f} s; import rospy+msgs p50 {:.2f} s".format(
            start["rosrun_trivial"]["p50"], start["import_rospy"]["p50"]),
        "p50 <= 0.6 s", start["node"]["p50"] <= 0.6))
    if "base" in start:
        rows.append(("start-up vs baseline (direct)", "node p50 {:.2f} s".format(
            start["node_direct"]["p50"]), "base p50 {:.2f} s".format(start["base"]["p50"]),
            "{:.2f}x".format(ratio(start["node_direct"]["p50"], start["base"]["p50"])), None))
    rows += baseline_rows(side["latency"], {
        "10/50 Hz": side["cpu_10hz_cmd_50hz_fb"], "line rate": side["cpu_line_rate_fb"],
        "10/50 Hz, odom unsubscribed": side["cpu_10hz_cmd_50hz_fb_no_odom"]})
    out = render(rows)
    out.append("twin: " + str(r["twin"]))
    for key in ("cpu_10hz_cmd_50hz_fb", "cpu_line_rate_fb", "cpu_10hz_cmd_50hz_fb_no_odom"):
        for who in ("node", "floor"):
            if key in side:
                names = side.get("{}_thread_names".format(who), {})
                out.append(key + ": " + threads_line(side[key], who, names))
    for key, label in (("gil", "odom subscribed"), ("gil_no_odom", "odom unsubscribed")):
        if key in side:
            out.append(gil_line(side[key], label))
    lat = side["latency"]
    out.append("lost (commands / feedback): " + "; ".join(
        "{} {} / {}".format(k, v["lost_commands"], v.get("lost_feedback", "-"))
        for k, v in lat.items()))
    return out


def render(rows: List[Row]) -> List[str]:
    """The rows as aligned text lines, with a header and a verdict column."""
    out = ["{:<32} {:<44} {:<64} {:<26} {}".format("figure", "measured", "same run",
                                                   "target", "")]
    for name, meas, ref, target, ok in rows:
        verdict = "" if ok is None else ("meets" if ok else "MISSES")
        out.append("{:<32} {:<44} {:<64} {:<26} {}".format(name, meas, ref, target, verdict))
    return out


def table2(r: Dict, ros1: Optional[Dict]) -> List[str]:
    """The ROS 2 node against the rclpy floor (targets of the ROS 2 port), and against
    the ROS 1 node of ros1_bench.py's run where it is given."""
    s = r["ros2"]
    lat, cpu = s["latency"], s["cpu_10hz_cmd_50hz_fb"]
    node_cpu, floor_cpu = cpu["node"]["cpu_percent"], cpu["floor"]["cpu_percent"]
    p99, floor_p99 = lat["node"]["command"]["p99"], lat["floor"]["command"]["p99"]
    rss, floor_rss = cpu["node"]["rss_kib"] / 1024, cpu["floor"]["rss_kib"] / 1024
    hog = s["keepalive_cpu_hog"]
    rows: List[Row] = [
        ("command latency", "node " + ms(lat["node"]["command"]),
         "floor " + ms(lat["floor"]["command"]),
         "p99 <= {:g}x floor ({:.2f}x)".format(ROS2_P99_VS_FLOOR, ratio(p99, floor_p99)),
         p99 <= ROS2_P99_VS_FLOOR * floor_p99),
        ("feedback latency", "node " + ms(lat["node"]["feedback"]),
         "floor " + ms(lat["floor"]["feedback"]), "", None),
        ("CPU, 10 Hz cmd + 50 Hz fb", "node {:.2f} %".format(node_cpu),
         "floor {:.2f} %".format(floor_cpu), "<= {:g}x floor ({:.2f}x)".format(
             ROS2_CPU_ODOM_VS_FLOOR, ratio(node_cpu, floor_cpu)),
         node_cpu <= ROS2_CPU_ODOM_VS_FLOOR * floor_cpu),
        cpu_rows("10/50 Hz, odom unsubscribed", s["cpu_10hz_cmd_50hz_fb_no_odom"])[0][:3] +
        ("<= {:g}x floor ({:.2f}x)".format(ROS2_CPU_VS_FLOOR, ratio(
            s["cpu_10hz_cmd_50hz_fb_no_odom"]["node"]["cpu_percent"],
            s["cpu_10hz_cmd_50hz_fb_no_odom"]["floor"]["cpu_percent"])), None),
        odom_row(cpu, s["cpu_10hz_cmd_50hz_fb_no_odom"]),
        ("wakeups/s, 10/50", "node {:.0f}".format(cpu["node"]["wakeups_per_s"]),
         "floor {:.0f}".format(cpu["floor"]["wakeups_per_s"]), "", None),
        ("RSS after the run", "node {:.1f} MiB".format(rss), "floor {:.1f} MiB".format(floor_rss),
         "<= floor + {:g} MiB".format(ROS2_RSS_OVER_MIB), rss <= floor_rss + ROS2_RSS_OVER_MIB),
        ("keepalive gap, idle", ms(s["keepalive_idle"]), "", "", None),
        ("keepalive gap, beside 2 CPU hogs", ms(hog), "", "max <= {:g} ms".format(
            KEEPALIVE_MAX_MS), hog["max"] * 1e3 <= KEEPALIVE_MAX_MS),
        ("start-up, command -> 1st frame", "p50 {:.2f} s / max {:.2f} s".format(
            s["startup"]["node"]["p50"], s["startup"]["node"]["max"]), "", "", None),
    ]
    if ros1 is not None:
        one = ros1["side"]
        c1 = one["cpu_10hz_cmd_50hz_fb"]["node"]["cpu_percent"]
        p1 = one["latency"]["node"]["command"]["p99"]
        r1 = one["cpu_10hz_cmd_50hz_fb"]["node"]["rss_kib"] / 1024
        rows += [("vs ROS 1 node: CPU 10/50", "ROS 2 {:.2f} %".format(node_cpu),
                  "ROS 1 {:.2f} % ({:.2f}x)".format(c1, ratio(node_cpu, c1)), "", None),
                 ("vs ROS 1 node: command p99", "ROS 2 {:.2f} ms".format(p99 * 1e3),
                  "ROS 1 {:.2f} ms ({:.2f}x)".format(p1 * 1e3, ratio(p99, p1)), "", None),
                 ("vs ROS 1 node: RSS", "ROS 2 {:.1f} MiB".format(rss),
                  "ROS 1 {:.1f} MiB".format(r1), "", None)]
    windows = {"10/50 Hz": cpu, "10/50 Hz, odom unsubscribed": s["cpu_10hz_cmd_50hz_fb_no_odom"]}
    rows += baseline_rows(lat, windows)
    # the managed node, active, beside the unmanaged one: the lifecycle layer's cost
    rows += pair_rows(lat, windows, "node", "unmanaged", who="managed")
    out = render(rows)
    for who in ("node", "floor"):
        names = s.get("{}_thread_names".format(who), {})
        out.append("cpu_10hz_cmd_50hz_fb: " + threads_line(cpu, who, names))
    out.append("lost (commands / feedback): " + "; ".join(
        "{} {} / {}".format(k, v["lost_commands"], v.get("lost_feedback", "-"))
        for k, v in lat.items()))
    return out
