#!/usr/bin/env python3
"""The whole performance report in one command: runs every benchmark of docs/performance.md in
turn on this machine and rewrites the doc's last section ("The last full report", between its
markers) with each benchmark's command, wall time and output, and the plots in docs/figures
(speed_error.png from scripts/speed_error_report.py, growth.png from the cost-growth runs).
The sections above it explain the numbers; they quote the report they were written from.

Usage: performance_report.py [--build build/openmp] [--doc docs/performance.md] [--figures docs/figures]
                             [--states /tmp/repose-growth] [--quick] [--only NAME ...]
--quick runs every benchmark small (a few minutes in all) to check the pipeline; the full report
takes about an hour on 2 cores (settling the 160000-sphere pile for the growth runs, once, is a
third of it; the states are kept in --states)."""
import argparse
import datetime
import os
import platform
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
BEGIN, END = "<!-- performance_report: begin -->", "<!-- performance_report: end -->"
MPI = ["mpirun", "--oversubscribe", "--bind-to", "none"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])


def benchmarks(a):
    """(name, title, command, threads) in report order; quick versions are small."""
    b = lambda name: os.path.join(a.build, "benchmarks", name)
    q = a.quick
    out = [
        ("chute", "Whole run against LAMMPS (N = 8000)",
         [b("bench_chute")] + (["--n", "2000", "--steps", "200", "--prerun", "2000"] if q else ["--n", "8000"]), 2),
        ("kernels", "Kernels (Google Benchmark)",
         [b("bench_kernels")] + (["--benchmark_min_time=0.05"] if q else []), 2),
        ("analysis", "The analysis stage",
         [b("bench_analysis")] + (["--n", "2000", "--steps", "1000", "--prerun", "2000"] if q else ["--steps", "10000"]), 2),
        ("roofline", "Roofline estimate",
         [b("bench_roofline")] + (["--tile", "1", "1", "--repeat", "3"] if q else []), 2),
        ("speed_error", "Speed against error (with LAMMPS)",
         [sys.executable, os.path.join(HERE, "speed_error_report.py"), b("bench_speed_error")]
         + (["--out", os.path.join(a.scratch, "figures"), "--bench-args=--tau 0.3"] if q else ["--out", a.figures]), 2),
        ("hard_sphere_limit", "The hard-sphere limit",
         [b("bench_hard_sphere_limit")] + (["--tend", "0.5"] if q else []), 2),
        ("event_driven", "Event-driven collisions per second",
         [b("bench_event_driven")] + (["--cells", "8", "--collisions", "1e5"] if q else ["--cells", "30", "--collisions", "1e7"]), 1),
    ]
    return out


def growth_runs(a):
    """The cost-growth runs: (N, threads, command) on settled piles kept in a.states."""
    sizes = [2000, 8000] if a.quick else [2000, 8000, 32000, 160000]
    bench = os.path.join(a.build, "benchmarks", "bench_scaling")
    steps = ["--steps", "50", "--warmup", "50"] if a.quick else ["--steps", "500", "--warmup", "500"]
    runs = []
    for n in sizes:
        state = os.path.join(a.states, f"settled_{n}.h5")
        if not os.path.exists(state):
            os.makedirs(a.states, exist_ok=True)
            print(f"[report] settling the {n}-sphere pile once into {state}", flush=True)
            subprocess.run(MPI + ["-np", "1", bench, "--n", str(n), "--steps", "1", "--warmup", "0", "--plain",
                                  "--settle", "10000", "--state", state], check=True, capture_output=True,
                           env=dict(os.environ, OMP_NUM_THREADS="2", OMP_PROC_BIND="false"))
        for t in (1, 2):
            runs.append((n, t, ["/usr/bin/time", "-f", "peak_rss_kb %M"] + MPI + ["-np", "1", bench, "--n", str(n),
                                                                               "--plain", "--state", state] + steps))
    return runs


def run(command, threads):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_PROC_BIND="false")
    start = time.time()
    p = subprocess.run(command, capture_output=True, text=True, env=env)
    text = "\n".join(line for line in (p.stdout + p.stderr).splitlines() if "Kokkos::OpenMP::initialize" not in line
                     and not line.startswith("  In general") and not line.startswith("  For ")) + "\n"
    if p.returncode != 0:
        sys.exit(f"[report] failed ({p.returncode}): {' '.join(command)}\n{text}")
    return text, time.time() - start


def growth_plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for t, marker in ((1, "o-"), (2, "s-")):
        pts = sorted((n, rate) for n, th, rate, _ in rows if th == t)
        ax.semilogx([n for n, _ in pts], [r for _, r in pts], marker, label=f"{t} thread{'s' if t > 1 else ''}")
    ax.set_xlabel("flowing spheres N")
    ax.set_ylabel("particle-steps per second")
    ax.set_ylim(bottom=0)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def machine():
    cpu = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build/openmp")
    ap.add_argument("--doc", default="docs/performance.md")
    ap.add_argument("--figures", default="docs/figures")
    ap.add_argument("--states", default="/tmp/repose-growth")
    ap.add_argument("--scratch", default="/tmp/repose-report")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", nargs="*", help="names of the benchmarks to run (default: all, and the growth runs)")
    a = ap.parse_args()
    os.makedirs(a.scratch, exist_ok=True)
    figures = os.path.join(a.scratch, "figures") if a.quick else a.figures
    os.makedirs(figures, exist_ok=True)
    parts = []
    for name, title, command, threads in benchmarks(a):
        if a.only and name not in a.only:
            continue
        print(f"[report] {name}: {' '.join(command)}", flush=True)
        text, wall = run(command, threads)
        parts.append(f"### {title}\n`OMP_NUM_THREADS={threads} {' '.join(command)}` ({wall:.0f} s)\n\n```\n{text}```\n")
    if not a.only or "growth" in a.only:
        rows, lines = [], []
        for n, t, command in growth_runs(a):
            print(f"[report] growth N = {n}, {t} thread(s)", flush=True)
            text, _ = run(command, t)
            rate = float(re.search(r"([0-9.eE+]+) p-steps/s", text).group(1))
            rss = int(re.search(r"peak_rss_kb (\d+)", text).group(1))
            rows.append((n, t, rate, rss))
            lines.append(f"| {n} | {t} | {rate:.3g} | {rss / 1024:.0f} MB |")
        growth_plot(rows, os.path.join(figures, "growth.png"))
        parts.append("### Cost growth with N (bench_scaling --plain on settled piles)\n\n| N flowing | threads | "
                     "particle-steps/s | peak RSS |\n| --- | --- | --- | --- |\n" + "\n".join(lines) +
                     f"\n\n![cost growth]({os.path.relpath(os.path.join(figures, 'growth.png'), os.path.dirname(a.doc))})\n")
    stamp = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    section = (f"{BEGIN}\n## The last full report (scripts/performance_report.py)\n\n"
               f"Generated {stamp}{' (quick mode)' if a.quick else ''} on {machine()}, build `{a.build}`, by "
               f"`/usr/bin/python3 scripts/performance_report.py{' --quick' if a.quick else ''}`.\n\n" + "\n".join(parts) + END + "\n")
    doc = a.doc if not a.quick else os.path.join(a.scratch, "performance.md")
    text = open(a.doc).read()
    if BEGIN in text:
        text = text[:text.index(BEGIN)] + section + text[text.index(END) + len(END):].lstrip("\n")
    else:
        text = text.rstrip("\n") + "\n\n" + section
    tmp = doc + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, doc)  # atomically: a failed report leaves the doc as it was
    print(f"[report] wrote {doc}")


if __name__ == "__main__":
    main()
