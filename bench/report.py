#!/usr/bin/env python3
"""Turns tframe_bench JSON output into the tables of docs/performance.md.

    build/bench/tframe_bench --benchmark_min_time=0.1 --benchmark_format=json \
        --benchmark_out=bench.json
    python3 bench/report.py bench.json

Every ratio compares two rows of the same run (the machine is shared and noisy).
"""
import json
import sys

SIZES = [1000, 100000, 1000000, 10000000]


def load(path):
    with open(path) as f:
        data = json.load(f)
    rows = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = b["name"].replace("_median", "")
        rows[name] = b
    return data.get("context", {}), rows


def rate(rows, name):
    b = rows.get(name)
    return None if b is None else b.get("items_per_second")


def fmt_rate(x):
    if x is None:
        return "–"
    if x >= 1e9:
        return f"{x / 1e9:.2f} G/s"
    return f"{x / 1e6:.1f} M/s"


def fmt_ratio(x, percent=False):
    if x is None:
        return "–"
    return f"{100 * x:.0f} %" if percent else f"{x:.1f}×"


def ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


def best_isa(rows):
    for isa in ["avx512", "avx2", "sse2", "scalar"]:
        if any(f"tframe_{isa}_t1" in n for n in rows):
            return isa
    return "scalar"


def table(header, lines):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in line) + " |" for line in lines]
    return "\n".join(out)


def pair(rows, name):
    """The median per-round ratio of a paired benchmark (bench_main.cpp, paired())."""
    for key, b in rows.items():
        if key.startswith("pair/" + name + "/min_time") or key == "pair/" + name:
            return b.get("ratio")
    return None


def measured(rows, op, isa):
    """(type, N, name suffix, 1-thread rate) of every size an operation was run at."""
    for ty in ["float", "double"]:
        for n in SIZES:
            s = f"/{ty}/N:{n}"
            t1 = rate(rows, f"{op}/tframe_{isa}_t1{s}")
            if t1 is not None:
                yield ty, n, s, t1


def N(n):
    return f"10{'⁰¹²³⁴⁵⁶⁷⁸⁹'[len(str(n)) - 1]}" if str(n).strip("0") == "1" else str(n)


# (target, paired benchmark, N values, how the ratio is shown, pass test)
TARGETS = [
    ("one frame × N float points, 1 thread, ≥ 90 % of the 3-array copy", "points_of_copy/t1",
     [100000, 1000000, 10000000], "percent", lambda r: r >= 0.9),
    ("… ≥ 60 % of the FMA ceiling in L1", "points_of_fma_ceiling/t1", [1000], "percent", lambda r: r >= 0.6),
    ("… 2 threads, ≥ 80 % of the 2-thread copy", "points_of_copy/t2", [10000000], "percent", lambda r: r >= 0.8),
    ("… in place (`pts >>= f`), 1 thread, ≥ 90 % of the in-place probe", "points_inplace_of_rw/t1",
     [100000, 1000000, 10000000], "percent", lambda r: r >= 0.9),
    ("… in place, 2 threads, ≥ 80 %", "points_inplace_of_rw/t2", [10000000], "percent", lambda r: r >= 0.8),
    ("rigid composition ≥ 90 % of its 14→7-array probe", "compose_rigid_of_probe/t1",
     [100000, 1000000, 10000000], "percent", lambda r: r >= 0.9),
    ("moving composition, float, in cache, ≥ 10× the scalar loop", "compose_moving_of_scalar_loop/t1", [1000],
     "times", lambda r: r >= 10),
    ("… ≥ 80 % of its 42→21-array probe beyond cache", "compose_moving_of_probe/t1",
     [100000, 1000000, 10000000], "percent", lambda r: r >= 0.8),
    ("`pts >> f1 >> … >> f8` ≤ 1.2× one `pts >> f` (time)", "chain8_of_one", [1000, 10000, 100000, 1000000],
     "inverse", lambda r: 1 / r <= 1.2),
    ("portable within 10 % of `-march=native` (points kernel)", "points_portable_of_native",
     [1000, 100000, 1000000, 10000000], "percent", lambda r: r >= 0.9),
    ("… (moving-frame kernel)", "moving_portable_of_native", [1000, 100000, 1000000], "percent",
     lambda r: r >= 0.9),
    # Typed compiles to the unwrapped code; ±10 % is this machine's noise at this scale.
    ("Typed frames cost nothing (speed vs unwrapped, scalar moving compose; ±10 % is noise)",
     "typed_of_raw/scalar_moving_compose", [100000], "percent", lambda r: r >= 0.9),
    ("… (batch transform)", "typed_of_raw/batch_transform", [100000], "percent", lambda r: r >= 0.9),
]


def targets(rows):
    lines = []
    for what, name, sizes, shown, ok in TARGETS:
        vals, passed = [], []
        for n in sizes:
            r = pair(rows, f"{name}/N:{n}")
            if r is None:
                continue
            v = {"percent": f"{100 * r:.0f} %", "times": f"{r:.1f}×", "inverse": f"{1 / r:.2f}×"}[shown]
            vals.append(f"{v} ({N(n)})")
            passed.append(ok(r))
        if vals:
            verdict = "met" if all(passed) else ("not met" if not any(passed) else "met at some N")
            lines.append([what, ", ".join(vals), verdict])
    named = pair(rows, "named_of_raw/batch_transform/N:100000")
    if named is not None:
        lines.append(["(Named frames, batch transform: one name check per call)", f"{100 * named:.0f} % (10⁵)", "–"])
    if not lines:
        return []
    return ["### Against the targets (paired measurements)\n",
            table(["target", "measured (N)", ""], lines), ""]


def main(path):
    ctx, rows = load(path)
    isa = best_isa(rows)
    out = []
    out.append(f"Run: {ctx.get('date', '?')}, {ctx.get('num_cpus', '?')} CPUs at "
               f"{ctx.get('mhz_per_cpu', '?')} MHz (as reported), best path `{isa}`.\n")

    out += targets(rows)
    fma = rows.get("fma_peak/avx512_float", {}).get("fma_per_s")
    for ty in ["float", "double"]:
        lines = []
        for n in SIZES:
            s = f"/{ty}/N:{n}"
            t1 = rate(rows, f"transform/tframe_{isa}_t1{s}")
            t2 = rate(rows, f"transform/tframe_{isa}_t2{s}")
            p1 = rate(rows, f"transform/probe_copy3_t1{s}")
            p2 = rate(rows, f"transform/probe_copy3_t2{s}")
            e1 = rate(rows, f"transform/eigen_colwise_t1{s}")
            e2 = rate(rows, f"transform/eigen_noalias_t1{s}")
            sc = rate(rows, f"transform/tframe_scalar_t1{s}")
            lines.append([f"{n:.0e}", fmt_rate(t1), fmt_ratio(ratio(t1, p1), True), fmt_rate(t2),
                          fmt_ratio(ratio(t2, p2), True), fmt_ratio(ratio(t1, sc)), fmt_ratio(ratio(e1, p1), True),
                          fmt_ratio(ratio(e2, p1), True)])
        out.append(f"### One rigid frame × N {ty} points, out of place (`out = pts >> f`)\n")
        out.append(table(["N", f"{isa} 1 thread", "of 3-array copy", f"{isa} 2 threads", "of 2-thread copy",
                          "vs scalar path", "Eigen `(R*P).colwise()+t` of copy", "Eigen `noalias` + `colwise() +=` of copy"],
                         lines))
        out.append("")
        if ty == "float" and fma:
            t = rate(rows, f"transform/tframe_{isa}_t1/float/N:1000")
            if t:
                out.append(f"In L1 (N = 10³): {fmt_rate(t)} × 9 FMA per point = "
                           f"{100 * t * 9 / fma:.0f} % of the measured FMA ceiling ({fma / 1e9:.0f} G FMA/s).\n")
        lines = []
        for n in SIZES:
            s = f"/{ty}/N:{n}"
            t1 = rate(rows, f"transform_inplace/tframe_{isa}_t1{s}")
            t2 = rate(rows, f"transform_inplace/tframe_{isa}_t2{s}")
            p1 = rate(rows, f"transform_inplace/probe_rw3_t1{s}")
            p2 = rate(rows, f"transform_inplace/probe_rw3_t2{s}")
            lines.append([f"{n:.0e}", fmt_rate(t1), fmt_ratio(ratio(t1, p1), True), fmt_rate(t2),
                          fmt_ratio(ratio(t2, p2), True)])
        out.append(f"### In place (`pts >>= f`), {ty}\n")
        out.append(table(["N", "1 thread", "of in-place probe", "2 threads", "of 2-thread probe"], lines))
        out.append("")

    lines = []
    for ty in ["float", "double"]:
        for n in SIZES[:3]:
            s = f"/{ty}/N:{n}"
            c8 = rate(rows, f"chain8/tframe_{isa}_t1{s}")
            one = rate(rows, f"transform/tframe_{isa}_t1{s}")
            lines.append([ty, f"{n:.0e}", fmt_rate(c8), fmt_ratio(ratio(one, c8))])
    out.append("### `pts >> f1 >> … >> f8` (frames folded first) against one `pts >> f`\n")
    out.append(table(["type", "N", "rate", "time vs one frame"], lines))
    out.append("")

    for op, k in [("compose_rigid", 7), ("compose_moving", 21)]:
        lines = []
        for ty, n, s, t1 in measured(rows, op, isa):
            t2 = rate(rows, f"{op}/tframe_{isa}_t2{s}")
            p1 = rate(rows, f"{op}/probe_{2 * k}to{k}_t1{s}")
            p2 = rate(rows, f"{op}/probe_{2 * k}to{k}_t2{s}")
            sl = rate(rows, f"{op}/scalar_api_loop_t1{s}")
            nat = rate(rows, f"{op}/kernel_avx512_native_t1{s}")
            por = rate(rows, f"{op}/kernel_avx512_portable_t1{s}")
            lines.append([ty, f"{n:.0e}", fmt_rate(t1), fmt_ratio(ratio(t1, sl)), fmt_ratio(ratio(t1, p1), True),
                          fmt_rate(t2), fmt_ratio(ratio(t2, p2), True), fmt_ratio(ratio(por, nat), True)])
        title = "Rigid" if k == 7 else "Moving"
        out.append(f"### {title} frame composition, element-wise (`c = a >> b`)\n")
        out.append(table(["type", "N", f"{isa} 1 thread", "vs scalar `a[i] >> b[i]` loop",
                          f"of {2 * k}→{k}-array probe", "2 threads", "of 2-thread probe",
                          "portable / -march=native kernel"], lines))
        out.append("")

    ops = [("points_through_frames", "Points through a batch of frames (`out = pts >> frames`)"),
           ("points_through_moving_frame", "Points through one moving frame (`out = pts >> mf`, positions)"),
           ("outer", "Every frame × every point (`outer(frames, pts, out)`, 10 frames × N/10 points)"),
           ("moving_points_through_moving_frame", "Moving points through one moving frame (`mout = mpts >> mf`)"),
           ("moving_points_through_moving_frames",
            "Moving points through a batch of moving frames (`mout = mpts >> frames`)"),
           ("invert_moving", "Inverse of a batch of moving frames (`c = !a`)"),
           ("relative_moving", "Moving frames, `c = a << b` (a >> !b without building !b)")]
    for op, title in ops:
        lines = []
        for ty, n, s, t1 in measured(rows, op, isa):
            probes = [name for name in rows if name.startswith(f"{op}/probe_") and name.endswith(f"_t1{s}")]
            p1 = rate(rows, probes[0]) if probes else None
            p2 = rate(rows, probes[0].replace("_t1/", "_t2/")) if probes else None
            pattern = probes[0].split("/")[1][len("probe_"):-len("_t1")].replace("to", "→") if probes else "–"
            t2 = rate(rows, f"{op}/tframe_{isa}_t2{s}")
            lines.append([ty, f"{n:.0e}", fmt_rate(t1), fmt_ratio(ratio(t1, p1), True), pattern, fmt_rate(t2),
                          fmt_ratio(ratio(t2, p2), True), fmt_ratio(ratio(t1, rate(rows, f"{op}/tframe_scalar_t1{s}"))),
                          fmt_ratio(ratio(t1, rate(rows, f"{op}/scalar_api_loop_t1{s}")))])
        if lines:
            out.append(f"### {title}\n")
            out.append(table(["type", "N", f"{isa} 1 thread", "of probe", "probe arrays", "2 threads",
                              "of 2-thread probe", "vs scalar path", "vs scalar-class loop"], lines))
            out.append("")

    lines = []
    for n in SIZES:
        s = f"/float/N:{n}"
        por = rate(rows, f"transform/kernel_avx512_portable_t1{s}")
        nat = rate(rows, f"transform/kernel_avx512_native_t1{s}")
        lines.append([f"{n:.0e}", fmt_rate(por), fmt_rate(nat), fmt_ratio(ratio(por, nat), True)])
    out.append("### Portable binary against a `-march=native` build of the same point kernel (float)\n")
    out.append(table(["N", "portable AVX-512 path", "-march=native", "portable / native"], lines))
    packed = rate(rows, "stride/compose_moving_views/float/N:1024/stride:1024")
    padded = rate(rows, "stride/compose_moving_views/float/N:1024/stride:1040")
    if packed is not None and padded is not None:
        out.append("")
        out.append("### Arrays 4 KiB apart (moving composition of 1024 float frames through views)\n")
        out.append(table(["arrays apart", "rate", "vs 4160 bytes apart"],
                         [["4096 bytes (stride 1024)", fmt_rate(packed), fmt_ratio(ratio(packed, padded), True)],
                          ["4160 bytes (stride 1040)", fmt_rate(padded), "100 %"]]))
    print("\n".join(out))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "bench.json")
