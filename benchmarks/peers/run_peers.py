#!/usr/bin/python3
"""Peer benchmarks for fluidbed (issue 6): LIGGGHTS 3.8 (DEM) and OpenFOAM v1912 pisoFoam (gas).

Runs, in this order and one at a time:
  1. LIGGGHTS: in.settle (random insertion of 8000 volume-equivalent spheres, settle to rest,
     write_restart), then in.bench (warm-up, then 3 timed repetitions on the settled bed).
  2. OpenFOAM: blockMesh + pisoFoam on the empty 10 x 10 x 100 column, start-up steps, then
     3 timed chunks of steps.
  3. Optionally (--fluidbed-bench BIN) fluidbed's own Google Benchmark kernels for the same two
     cases, so that the ratio fluidbed / peer is measured in the same run on the same machine.

Prints one machine-readable line per peer (key=value, space separated) and writes peers.json to the
output directory (positional argument; default: a new temporary directory). Work directories are
created under the output directory, never in the source tree.

Use /usr/bin/python3 (standard library only).
"""
from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
LIGGGHTS_DIR = HERE / "liggghts"
OPENFOAM_CASE = HERE / "openfoam" / "column"
OPENFOAM_PROJECT_DIR = "/usr/share/openfoam"  # Debian's openfoam package (v1912)

LOOP_RE = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
SETTLED_RE = re.compile(r"^SETTLED ke=(\S+) rke=(\S+) vrms=(\S+) ztop=(\S+) natoms=(\d+)")
SETTLE_RE = re.compile(r"^SETTLE chunk=(\d+) ke=(\S+)")
BENCH_RE = re.compile(r"^BENCH rep=(\d+) steps=(\d+) ke=(\S+) vrms=(\S+) ztop=(\S+) contacts=(\S+) wall_contacts=(\S+)")
NEIGH_RE = re.compile(r"^Total # of neighbors = (\d+)")
EXEC_RE = re.compile(r"^ExecutionTime = ([0-9.eE+-]+) s\s+ClockTime = ([0-9.eE+-]+) s")
GAMG_RE = re.compile(r"^GAMG:\s+Solving for p,.*No Iterations (\d+)")
UITER_RE = re.compile(r"^smoothSolver:\s+Solving for U[xyz],.*No Iterations (\d+)")


def log(msg: str) -> None:
    print(f"[run_peers {time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


def machine_load() -> dict:
    """Load average and the busiest processes, to tell whether the machine was shared/busy."""
    info: dict = {"nproc": os.cpu_count()}
    try:
        info["loadavg"] = Path("/proc/loadavg").read_text().split()[:3]
    except OSError:
        pass
    try:
        out = subprocess.run(["ps", "-eo", "pcpu,comm", "--sort=-pcpu"], capture_output=True, text=True, timeout=10).stdout
        info["top_processes"] = [" ".join(line.split()) for line in out.splitlines()[1:6]]
    except (OSError, subprocess.SubprocessError):
        pass
    return info


def run_logged(cmd: list[str], cwd: Path, logfile: Path, env: dict | None = None, timeout: float | None = None,
               on_line=None) -> int:
    """Run cmd, tee stdout+stderr to logfile, optionally call on_line(line, t_wall, pid) for each line."""
    with open(logfile, "w") as f:
        proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1)
        t_end = None if timeout is None else time.monotonic() + timeout
        assert proc.stdout is not None
        for line in proc.stdout:
            now = time.monotonic()
            f.write(line)
            if on_line is not None:
                on_line(line.rstrip("\n"), now, proc.pid)
            if t_end is not None and now > t_end:
                proc.kill()
                raise RuntimeError(f"{cmd[0]} exceeded {timeout} s (log: {logfile})")
        return proc.wait()


def process_cpu_s(pid: int) -> float | None:
    """User + system CPU seconds of a running process (clock-tick resolution), from /proc."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return None


def single_core_env() -> dict:
    env = dict(os.environ)
    env.update({"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"})
    return env


# ----------------------------------------------------------------------------------------------
# LIGGGHTS
# ----------------------------------------------------------------------------------------------
def run_liggghts(out: Path, args) -> dict:
    exe = shutil.which("liggghts")
    if exe is None:
        raise RuntimeError("liggghts not found: run benchmarks/peers/install.sh")
    # LIGGGHTS block-buffers its screen output into a pipe; line buffering (coreutils stdbuf) lets the
    # runner sample the process CPU time when each repetition's line appears.
    stdbuf = shutil.which("stdbuf")
    launch = [stdbuf, "-oL", exe] if stdbuf else [exe]
    work = out / "liggghts"
    work.mkdir(parents=True, exist_ok=True)
    for name in ("in.settle", "in.bench", "params.liggghts"):
        shutil.copy2(LIGGGHTS_DIR / name, work / name)
    env = single_core_env()
    restart = Path(args.bed).resolve() if args.bed else work / "bed.restart"
    result: dict = {"peer": "liggghts", "case": "8000_spheres_settled", "cores": 1}

    t0 = time.monotonic()
    if args.bed and restart.exists():
        log(f"liggghts: reusing settled bed {restart}")
        result["settle"] = {"reused": str(restart)}
    else:
        log("liggghts: inserting and settling 8000 spheres (in.settle)")
        settle: dict = {"chunks": []}

        def on_settle(line: str, _t: float, _pid: int) -> None:
            m = SETTLE_RE.match(line)
            if m:
                settle["chunks"].append({"chunk": int(m.group(1)), "ke_J": float(m.group(2))})
            m = SETTLED_RE.match(line)
            if m:
                settle.update(ke_J=float(m.group(1)), rke_J=float(m.group(2)), vrms_m_s=float(m.group(3)),
                              bed_top_m=float(m.group(4)), atoms=int(m.group(5)))
            m = LOOP_RE.match(line)
            if m:
                settle["steps"] = settle.get("steps", 0) + int(m.group(3))

        rc = run_logged([*launch, "-in", "in.settle", "-log", "log.settle.lammps", "-var", "restart", str(restart),
                         "-var", "ketol", str(args.ketol), "-var", "maxchunks", str(args.settle_maxchunks)],
                        work, work / "log.settle", env=env, timeout=args.timeout, on_line=on_settle)
        if rc != 0 or not restart.exists():
            raise RuntimeError(f"in.settle failed (rc {rc}), see {work / 'log.settle'}")
        settle["wall_s"] = round(time.monotonic() - t0, 2)
        settle["at_rest"] = settle.get("ke_J", 1.0) < args.ketol
        if settle.get("atoms") != 8000:
            raise RuntimeError(f"expected 8000 atoms after settling, got {settle.get('atoms')}")
        if not settle["at_rest"]:
            log(f"liggghts: WARNING bed not at rest after {settle.get('steps')} steps (ke {settle.get('ke_J')} J)")
        result["settle"] = settle

    log(f"liggghts: timing the settled bed (in.bench, {args.lg_warmup} warm-up + 3 x {args.lg_steps} steps)")
    loops: list[dict] = []
    reps: list[dict] = []
    neighbors: list[int] = []

    cpu_marks: list[float | None] = []  # process CPU time at the BENCH lines (after warm-up, after each rep)

    def on_bench(line: str, _t: float, pid: int) -> None:
        m = LOOP_RE.match(line)
        if m:
            loops.append({"seconds": float(m.group(1)), "procs": int(m.group(2)), "steps": int(m.group(3)), "atoms": int(m.group(4))})
        if line.startswith("BENCH "):  # `print` flushes LIGGGHTS' screen output, so the line arrives now
            cpu_marks.append(process_cpu_s(pid))
        m = BENCH_RE.match(line)
        if m:
            reps.append({"rep": int(m.group(1)), "ke_J": float(m.group(3)), "vrms_m_s": float(m.group(4)),
                         "bed_top_m": float(m.group(5)), "contacts": int(float(m.group(6))), "wall_contacts": int(float(m.group(7)))})
        m = NEIGH_RE.match(line)
        if m:
            neighbors.append(int(m.group(1)))

    t1 = time.monotonic()
    rc = run_logged([*launch, "-in", "in.bench", "-log", "log.bench.lammps", "-var", "restart", str(restart),
                     "-var", "warmup", str(args.lg_warmup), "-var", "steps", str(args.lg_steps)],
                    work, work / "log.bench", env=env, timeout=args.timeout, on_line=on_bench)
    if rc != 0:
        raise RuntimeError(f"in.bench failed (rc {rc}), see {work / 'log.bench'}")
    timed = [lp for lp in loops if lp["steps"] == args.lg_steps][-3:]
    if len(timed) != 3:
        raise RuntimeError(f"expected 3 timed LIGGGHTS runs, parsed {loops}")
    ms = [1e3 * lp["seconds"] / lp["steps"] for lp in timed]
    cpu_ms = None
    if len(cpu_marks) == 4 and all(c is not None for c in cpu_marks):
        cpu_ms = [1e3 * (cpu_marks[i + 1] - cpu_marks[i]) / args.lg_steps for i in range(3)]
    result.update(
        ms_per_step=round(statistics.median(ms), 4),
        ms_per_step_min=round(min(ms), 4),
        ms_per_step_reps=[round(x, 4) for x in ms],
        steps=args.lg_steps,
        reps=3,
        cpu_ms_per_step=round(statistics.median(cpu_ms), 4) if cpu_ms else None,
        cpu_ms_per_step_reps=[round(x, 4) for x in cpu_ms] if cpu_ms else None,
        timer="LIGGGHTS 'Loop time' (wall clock); cpu_ms_per_step: process user+system CPU time from /proc between reps",
        contacts=reps[-1]["contacts"] if reps else None,
        wall_contacts=reps[-1]["wall_contacts"] if reps else None,
        atoms=timed[-1]["atoms"],
        procs=timed[-1]["procs"],
        neighbor_pairs=neighbors[-1] if neighbors else None,
        bed_during_timing=reps,
        bench_wall_s=round(time.monotonic() - t1, 2),
        wall_s=round(time.monotonic() - t0, 2),
        workdir=str(work),
    )
    return result


# ----------------------------------------------------------------------------------------------
# OpenFOAM
# ----------------------------------------------------------------------------------------------
def openfoam_env() -> dict:
    env = single_core_env()
    # The Debian package installs the binaries in /usr/bin and the etc/ tree in /usr/share/openfoam.
    # Sourcing its etc/bashrc prints errors (bin/foamEtcFile is not shipped); the applications only
    # need WM_PROJECT_DIR to find etc/controlDict.
    env.setdefault("WM_PROJECT_DIR", OPENFOAM_PROJECT_DIR)
    env.setdefault("WM_PROJECT", "OpenFOAM")
    env.setdefault("WM_PROJECT_VERSION", "v1912")
    return env


def run_openfoam(out: Path, args) -> dict:
    for tool in ("blockMesh", "pisoFoam", "foamDictionary"):
        if shutil.which(tool) is None:
            raise RuntimeError(f"{tool} not found: run benchmarks/peers/install.sh")
    work = out / "openfoam" / "column"
    if work.exists():
        shutil.rmtree(work)
    shutil.copytree(OPENFOAM_CASE, work)
    env = openfoam_env()
    dt = 1e-4
    total = args.of_startup + 3 * args.of_steps
    end_time = f"{total * dt:.10g}"
    subprocess.run(["foamDictionary", "-entry", "endTime", "-set", end_time, "system/controlDict"],
                   cwd=work, env=env, check=True, capture_output=True)
    t0 = time.monotonic()
    log("openfoam: blockMesh 10 x 10 x 100")
    if run_logged(["blockMesh"], work, work / "log.blockMesh", env=env, timeout=120) != 0:
        raise RuntimeError(f"blockMesh failed, see {work / 'log.blockMesh'}")

    log(f"openfoam: pisoFoam {args.of_startup} start-up + 3 x {args.of_steps} steps (dt 1e-4 s)")
    steps: list[dict] = []  # per completed step: wall time at its end, ExecutionTime, iterations
    cur = {"p_iters": 0, "u_iters": 0}

    def on_line(line: str, t: float, _pid: int) -> None:
        m = GAMG_RE.match(line)
        if m:
            cur["p_iters"] += int(m.group(1))
            return
        m = UITER_RE.match(line)
        if m:
            cur["u_iters"] += int(m.group(1))
            return
        m = EXEC_RE.match(line)
        if m:
            steps.append({"wall": t, "exec_s": float(m.group(1)), "p_iters": cur["p_iters"], "u_iters": cur["u_iters"]})
            cur["p_iters"] = cur["u_iters"] = 0

    t1 = time.monotonic()
    rc = run_logged(["pisoFoam"], work, work / "log.pisoFoam", env=env, timeout=args.timeout, on_line=on_line)
    wall = time.monotonic() - t1
    if rc != 0 or len(steps) != total:
        raise RuntimeError(f"pisoFoam failed (rc {rc}, {len(steps)} of {total} steps), see {work / 'log.pisoFoam'}")
    wall_ms, cpu_ms, p_it, u_it = [], [], [], []
    for r in range(3):
        a = args.of_startup - 1 + r * args.of_steps  # index of the last step before this chunk
        b = a + args.of_steps
        wall_ms.append(1e3 * (steps[b]["wall"] - steps[a]["wall"]) / args.of_steps)
        cpu_ms.append(1e3 * (steps[b]["exec_s"] - steps[a]["exec_s"]) / args.of_steps)
        chunk = steps[a + 1:b + 1]
        p_it.append(sum(s["p_iters"] for s in chunk) / len(chunk))
        u_it.append(sum(s["u_iters"] for s in chunk) / len(chunk))
    return {
        "peer": "pisofoam",
        "case": "column_10x10x100",
        "cores": 1,
        "ms_per_step": round(statistics.median(wall_ms), 4),
        "ms_per_step_min": round(min(wall_ms), 4),
        "ms_per_step_reps": [round(x, 4) for x in wall_ms],
        "cpu_ms_per_step": round(statistics.median(cpu_ms), 4),
        "cpu_ms_per_step_reps": [round(x, 4) for x in cpu_ms],
        "steps": args.of_steps,
        "reps": 3,
        "startup_steps": args.of_startup,
        "timer": "wall clock between the ExecutionTime lines of the log (cpu_ms_per_step: ExecutionTime, process CPU time, 10 ms resolution)",
        "p_gamg_iterations_per_step": round(statistics.median(p_it), 2),
        "u_smooth_iterations_per_step": round(statistics.median(u_it), 2),
        "cells": 10000,
        "pisofoam_wall_s": round(wall, 2),
        "wall_s": round(time.monotonic() - t0, 2),
        "workdir": str(work),
    }


# ----------------------------------------------------------------------------------------------
# fluidbed (optional, for the ratio measured in the same run)
# ----------------------------------------------------------------------------------------------
FLUIDBED_CASES = {
    "dem": (r"^BM_DemStepPaperBed/[12]/real_time$", "8000_rods_settled"),
    "gas": (r"^BM_GasStep/n:10/threads:[12]/bed:0/predictor:1/real_time$", "column_10x10x100"),
}


def run_fluidbed(out: Path, args, kinds: list[str]) -> list[dict]:
    src = Path(args.fluidbed_bench).resolve()
    if not src.exists():
        raise RuntimeError(f"fluidbed benchmark binary {src} not found")
    work = out / "fluidbed"
    work.mkdir(parents=True, exist_ok=True)
    exe = work / "fluidbed_bench"
    if not exe.exists():
        shutil.copy2(src, exe)  # a private copy: the build tree may be rebuilt while we run
    bed = Path(args.fluidbed_bed).resolve()
    env = dict(os.environ)
    env["FLUIDBED_BED"] = str(bed)
    results = []
    for kind in kinds:
        flt, case = FLUIDBED_CASES[kind]
        if kind == "dem" and not bed.exists():
            log(f"fluidbed: no settled bed {bed}; skipping the DEM kernel")
            continue
        log(f"fluidbed: {kind} kernels ({flt})")
        jf = work / f"{kind}.json"
        rc = run_logged([str(exe), f"--benchmark_filter={flt}", "--benchmark_repetitions=3",
                         "--benchmark_report_aggregates_only=true", f"--benchmark_out={jf}", "--benchmark_out_format=json"],
                        work, work / f"log.{kind}", env=env, timeout=args.timeout)
        if rc != 0 or not jf.exists():
            raise RuntimeError(f"fluidbed_bench {kind} failed (rc {rc}), see {work / f'log.{kind}'}")
        data = json.loads(jf.read_text())
        for b in data.get("benchmarks", []):
            if b.get("aggregate_name") != "median" or b.get("error_occurred"):
                continue
            name = b["run_name"]
            threads = int(re.search(r"(?:threads:|BM_DemStepPaperBed/)(\d+)", name).group(1))
            unit = {"ms": 1.0, "us": 1e-3, "ns": 1e-6, "s": 1e3}[b.get("time_unit", "ns")]
            results.append({"peer": "fluidbed", "kind": kind, "case": case, "threads": threads,
                            "ms_per_step": round(b["real_time"] * unit, 4),
                            # Google Benchmark's cpu_time is the CPU time of the benchmark (main) thread
                            # only: comparable to the peers' CPU time for threads=1 alone
                            "cpu_ms_per_step": round(b["cpu_time"] * unit, 4), "benchmark": name,
                            "counters": {k: b[k] for k in ("particles", "pairs", "contacts", "p_iters", "mom_iters", "cells") if k in b}})
    return results


def report_fluidbed(report: dict, fb: list[dict]) -> None:
    peers = {p["peer"]: p for p in report["peers"]}
    for r in fb:
        ref = peers.get("liggghts" if r["kind"] == "dem" else "pisofoam")
        if ref:
            # ratio = fluidbed time / peer time (< 1 means fluidbed is faster); wall clock, and CPU time
            # for the 1-thread kernels (less sensitive to other jobs on a shared machine)
            r["peer_ms_per_step"] = ref["ms_per_step"]
            r["ratio_to_peer"] = round(r["ms_per_step"] / ref["ms_per_step"], 3)
            if r["threads"] == 1 and ref.get("cpu_ms_per_step"):
                r["peer_cpu_ms_per_step"] = ref["cpu_ms_per_step"]
                r["cpu_ratio_to_peer"] = round(r["cpu_ms_per_step"] / ref["cpu_ms_per_step"], 3)
        report["peers"].append(r)
        print(kv_line(r, ["peer", "case", "ms_per_step", "cpu_ms_per_step", "threads", "ratio_to_peer", "cpu_ratio_to_peer"]),
              flush=True)


def kv_line(d: dict, keys: list[str]) -> str:
    return " ".join(f"{k}={d[k]}" for k in keys if k in d and d[k] is not None)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir", nargs="?", help="output directory (default: a new temporary directory)")
    ap.add_argument("--skip-liggghts", action="store_true")
    ap.add_argument("--skip-openfoam", action="store_true")
    ap.add_argument("--bed", help="reuse this LIGGGHTS restart file (settled bed) if it exists, else write it there")
    ap.add_argument("--ketol", type=float, default=1e-6, help="total translational KE (J) below which the bed is at rest (default 1e-6)")
    ap.add_argument("--settle-maxchunks", type=int, default=30, help="max settling chunks of 5000 steps (default 30)")
    ap.add_argument("--lg-warmup", type=int, default=1000, help="untimed LIGGGHTS steps after the restart (default 1000)")
    ap.add_argument("--lg-steps", type=int, default=3000, help="timed LIGGGHTS steps per repetition (default 3000)")
    ap.add_argument("--of-startup", type=int, default=100, help="untimed pisoFoam start-up steps (default 100)")
    ap.add_argument("--of-steps", type=int, default=1000, help="timed pisoFoam steps per repetition (default 1000)")
    ap.add_argument("--fluidbed-bench", help="fluidbed_bench binary: also time fluidbed's kernels and report the ratios")
    ap.add_argument("--fluidbed-bed", default=str(REPO / "runs" / "paper_bed" / "initial.h5"),
                    help="settled rod bed for fluidbed's DEM kernel (default runs/paper_bed/initial.h5)")
    ap.add_argument("--timeout", type=float, default=900, help="per-program timeout in seconds (default 900)")
    args = ap.parse_args()

    out = Path(args.outdir).resolve() if args.outdir else Path(tempfile.mkdtemp(prefix="fluidbed_peers_"))
    try:
        out.relative_to(HERE)
        raise SystemExit("refusing to write work directories inside benchmarks/peers/")
    except ValueError:
        pass
    out.mkdir(parents=True, exist_ok=True)
    log(f"output directory {out}")

    t0 = time.monotonic()
    report: dict = {"started": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "load_before": machine_load(), "peers": []}
    try:
        report["cpu_model"] = next((l.split(":", 1)[1].strip() for l in Path("/proc/cpuinfo").read_text().splitlines()
                                    if l.startswith("model name")), None)
    except OSError:
        pass
    fb_kinds = []  # fluidbed's kernel for each peer runs right after that peer (same machine load)
    if not args.skip_liggghts:
        r = run_liggghts(out, args)
        report["peers"].append(r)
        print(kv_line(r, ["peer", "case", "ms_per_step", "ms_per_step_min", "cpu_ms_per_step", "steps", "reps", "cores"]), flush=True)
        fb_kinds.append("dem")
        if args.fluidbed_bench:
            report_fluidbed(report, run_fluidbed(out, args, ["dem"]))
    if not args.skip_openfoam:
        r = run_openfoam(out, args)
        report["peers"].append(r)
        print(kv_line(r, ["peer", "case", "ms_per_step", "ms_per_step_min", "cpu_ms_per_step", "steps", "reps", "cores"]), flush=True)
        fb_kinds.append("gas")
        if args.fluidbed_bench:
            report_fluidbed(report, run_fluidbed(out, args, ["gas"]))
    if args.fluidbed_bench and not fb_kinds:
        report_fluidbed(report, run_fluidbed(out, args, ["dem", "gas"]))
    report["load_after"] = machine_load()
    report["total_wall_s"] = round(time.monotonic() - t0, 2)
    (out / "peers.json").write_text(json.dumps(report, indent=2) + "\n")
    log(f"done in {report['total_wall_s']} s; wrote {out / 'peers.json'}")
    print(f"peers_json={out / 'peers.json'} total_wall_s={report['total_wall_s']}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
