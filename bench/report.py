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


def main(path):
    ctx, rows = load(path)
    isa = best_isa(rows)
    out = []
    out.append(f"Run: {ctx.get('date', '?')}, {ctx.get('num_cpus', '?')} CPUs at "
               f"{ctx.get('mhz_per_cpu', '?')} MHz (as reported), best path `{isa}`.\n")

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
        for ty in ["float", "double"]:
            for n in SIZES:
                s = f"/{ty}/N:{n}"
                t1 = rate(rows, f"{op}/tframe_{isa}_t1{s}")
                if t1 is None:
                    continue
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

    lines = []
    for n in SIZES:
        s = f"/float/N:{n}"
        por = rate(rows, f"transform/kernel_avx512_portable_t1{s}")
        nat = rate(rows, f"transform/kernel_avx512_native_t1{s}")
        lines.append([f"{n:.0e}", fmt_rate(por), fmt_rate(nat), fmt_ratio(ratio(por, nat), True)])
    out.append("### Portable binary against a `-march=native` build of the same point kernel (float)\n")
    out.append(table(["N", "portable AVX-512 path", "-march=native", "portable / native"], lines))
    lines = []
    for op in ["scalar_moving_compose", "batch_transform"]:
        raw = rate(rows, f"checked/{op}/raw/float/N:100000")
        for kind in ["typed", "named"]:
            r = rate(rows, f"checked/{op}/{kind}/float/N:100000")
            if r is not None:
                lines.append([op, kind, fmt_rate(raw), fmt_rate(r), fmt_ratio(ratio(r, raw), True)])
    if lines:
        out.append("")
        out.append("### Checked frames against the unwrapped operation (float, N = 10⁵)\n")
        out.append(table(["operation", "wrapper", "unwrapped", "wrapped", "wrapped / unwrapped"], lines))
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
