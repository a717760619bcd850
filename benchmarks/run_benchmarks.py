"""Benchmarks of strike-fmu (run with ``make bench``).

Each case reports the median wall time over repeated runs after a warm-up run, the number of
right-hand-side evaluations and steps, and compares with its target. Targets are checked here,
never as timed assertions in the test suite. Exit status 0 whatever the timings: a benchmark
reports, CI tests.

The ensemble case (``strike_fmu.ensemble`` on local dask clusters, examples/ensemble_mk84.toml)
reports the throughput with 1 and 2 workers and the client's and workers' memory against the
number of members; ``--no-ensemble`` skips it.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

from strike_fmu.engine import Simulation, simulate
from strike_fmu.scenario import load_scenario

CASES = {}


def case(name, target_s):
    def register(fn):
        CASES[name] = (fn, target_s)
        return fn
    return register


def integrate(scenario):
    """Wall time (s) of one whole integration of ``scenario`` and its solver statistics."""
    sim = Simulation(scenario)
    start = time.perf_counter()
    sim.advance_to(scenario.solver.max_time)
    elapsed = time.perf_counter() - start
    return elapsed, {"nfev": sim.dynamics.nfev, "nsteps": sim.nsteps, "nrejected": sim.nrejected,
                     "stop_reason": sim.stop_reason}


@case("default drop: integration (air → water → sediment, at rest)", 0.1)
def default_integration():
    return integrate(load_scenario())


@case("default drop: simulate() incl. trajectory table and summary", None)
def default_simulate():
    scenario = load_scenario()
    start = time.perf_counter()
    result = simulate(scenario)
    elapsed = time.perf_counter() - start
    return elapsed, {"nfev": result.stats["nfev"], "rows": len(result.trajectory),
                     "stop_reason": result.stop_reason}


EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@case("MK-84 at 300 m/s, 60 deg: supercavitating entry to rest (examples/mk84_300ms_60deg.toml)",
      None)
def supercavitating_entry():
    return integrate(load_scenario(EXAMPLES / "mk84_300ms_60deg.toml"))


#: Target: the FMU run through fmpy at its DefaultExperiment step takes at most this many times
#: the direct run (issue: "at the default communication step it takes at most 1.5x").
FMU_RATIO_TARGET = 1.5


def fmu_report(repeats: int):
    """Time ``Strike35.fmu`` through fmpy (DefaultExperiment step) against ``simulate()``."""
    import tempfile

    from strike_fmu.fmu import DEFAULT_COMMUNICATION_STEP, build_fmu, run_fmu

    scenario = load_scenario()
    with tempfile.TemporaryDirectory() as folder:
        fmu = build_fmu(folder, reference=False)
        run_fmu(fmu, step_size=DEFAULT_COMMUNICATION_STEP, plots=False)  # warm-up
        fmu_times, direct_times = [], []
        for _ in range(repeats):
            start = time.perf_counter()
            run_fmu(fmu, step_size=DEFAULT_COMMUNICATION_STEP, plots=False)
            fmu_times.append(time.perf_counter() - start)
            start = time.perf_counter()
            simulate(scenario)
            direct_times.append(time.perf_counter() - start)
    fmu_median, direct_median = statistics.median(fmu_times), statistics.median(direct_times)
    ratio = fmu_median / direct_median
    verdict = "meets" if ratio <= FMU_RATIO_TARGET else "MISSES"
    print(f"default drop through Strike35.fmu in fmpy (step {DEFAULT_COMMUNICATION_STEP} s)\n"
          f"  median {fmu_median:.4f} s vs direct simulate() {direct_median:.4f} s: "
          f"{ratio:.2f}x, target {FMU_RATIO_TARGET}x: {verdict}")
    return {"case": "fmu vs direct", "fmu_median_s": fmu_median,
            "direct_median_s": direct_median, "ratio": ratio, "target_ratio": FMU_RATIO_TARGET,
            "communication_step_s": DEFAULT_COMMUNICATION_STEP, "verdict": verdict}


# --------------------------------------------------------------------------------------------
# Ensemble on dask.distributed: scaling with workers, memory against the number of members
# --------------------------------------------------------------------------------------------
ENSEMBLE_SPEC = Path(__file__).resolve().parent.parent / "examples" / "ensemble_mk84.toml"
#: Target: throughput with 2 workers at least this many times that with 1 (a 2-core machine).
ENSEMBLE_SPEEDUP_TARGET = 1.7
#: Members of the throughput runs (about 0.1 s each).
ENSEMBLE_THROUGHPUT_MEMBERS = 80
#: Ensemble sizes whose client and worker memory are compared (4x the members).
ENSEMBLE_MEMORY_MEMBERS = (40, 160)
#: Target: memory with 4x the members at most this many times that with 1x ("does not grow").
#: What remains in the client is dask's: its message logs (ring buffers of
#: strike_fmu.ensemble.SHORT_LOG_LENGTH messages, full after about ten tasks) and its key cache
#: (an LRU cache of 100 000 task keys, about 0.2 kB a task, i.e. a batch of members).
ENSEMBLE_MEMORY_GROWTH_TARGET = 1.25


def _worker_peak_rss_bytes():
    """Peak resident set size of the calling (worker) process, bytes (Linux ru_maxrss is KiB)."""
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def _ensemble_pass(workers, members, out, trace_memory=False):
    """One ensemble on a fresh local cluster after a warm-up; return its measurements."""
    import tracemalloc

    from strike_fmu.ensemble import (MEMBERS_CSV, dask_client, load_ensemble_spec, read_members,
                                     run_members)

    spec = load_ensemble_spec(ENSEMBLE_SPEC)
    with dask_client(workers=workers) as client:
        run_members(spec.with_members(2 * workers), out / "warm-up", client)  # imports, registry
        if trace_memory:
            tracemalloc.start()
        run = run_members(spec.with_members(members), out / "run", client)
        client_retained, client_peak = (tracemalloc.get_traced_memory() if trace_memory
                                        else (None, None))
        tracemalloc.stop()  # does nothing when not tracing
        worker_peaks = list(client.run(_worker_peak_rss_bytes).values())
    failures = [r["error"] for r in read_members(out / "run" / MEMBERS_CSV) if r["error"]]
    return {"workers": workers, "members": members, "wall_time_s": run.wall_time_s,
            "first_error": failures[0] if failures else "",
            "members_per_s": run.members_run / run.wall_time_s,
            "members_failed": run.members_failed, "batch_size": run.batch_size,
            "client_tracemalloc_peak_bytes": client_peak,
            "client_tracemalloc_retained_bytes": client_retained,
            "worker_peak_rss_bytes": max(worker_peaks)}


def ensemble_report():
    """Throughput of 1 and 2 workers, and memory for 40 and 160 members (2 workers)."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        one = _ensemble_pass(1, ENSEMBLE_THROUGHPUT_MEMBERS, tmp / "one")
        two = _ensemble_pass(2, ENSEMBLE_THROUGHPUT_MEMBERS, tmp / "two")
        memory = [_ensemble_pass(2, n, tmp / f"memory-{n}", trace_memory=True)
                  for n in ENSEMBLE_MEMORY_MEMBERS]
    speedup = two["members_per_s"] / one["members_per_s"]
    small, large = memory[-2:]
    client_growth = large["client_tracemalloc_peak_bytes"] / small["client_tracemalloc_peak_bytes"]
    worker_growth = large["worker_peak_rss_bytes"] / small["worker_peak_rss_bytes"]

    def verdict(ok):
        return "meets" if ok else "MISSES"

    mib = 1024.0 ** 2
    print(f"ensemble ({ENSEMBLE_SPEC.name}): throughput, {ENSEMBLE_THROUGHPUT_MEMBERS} members")
    for r in (one, two):
        print(f"  {r['workers']} worker(s): {r['members_per_s']:.2f} members/s "
              f"({r['wall_time_s']:.2f} s, batch {r['batch_size']}, "
              f"{r['members_failed']} failed)")
        if r["first_error"]:
            print(f"    first failure: {r['first_error'][:200]}")
    print(f"  speed-up 2 vs 1 workers: {speedup:.2f}x  target >= {ENSEMBLE_SPEEDUP_TARGET}x: "
          f"{verdict(speedup >= ENSEMBLE_SPEEDUP_TARGET)}")
    print("ensemble: memory against the number of members (2 workers)")
    for r in memory:
        print(f"  {r['members']:4d} members: client tracemalloc peak "
              f"{r['client_tracemalloc_peak_bytes'] / mib:.2f} MiB (retained "
              f"{r['client_tracemalloc_retained_bytes'] / mib:.2f} MiB), worker peak RSS "
              f"{r['worker_peak_rss_bytes'] / mib:.1f} MiB")
    growth_ok = max(client_growth, worker_growth) <= ENSEMBLE_MEMORY_GROWTH_TARGET
    print(f"  growth {small['members']} -> {large['members']} members: "
          f"client {client_growth:.2f}x, worker {worker_growth:.2f}x  target <= "
          f"{ENSEMBLE_MEMORY_GROWTH_TARGET}x: {verdict(growth_ok)}")
    return {"case": "ensemble", "throughput": [one, two], "speedup": speedup,
            "speedup_target": ENSEMBLE_SPEEDUP_TARGET,
            "speedup_verdict": verdict(speedup >= ENSEMBLE_SPEEDUP_TARGET),
            "memory": memory, "client_memory_growth": client_growth,
            "worker_memory_growth": worker_growth,
            "memory_growth_target": ENSEMBLE_MEMORY_GROWTH_TARGET,
            "memory_verdict": verdict(growth_ok)}


def run(names, repeats):
    report = []
    for name in names:
        fn, target = CASES[name]
        fn()  # warm-up
        times, info = [], {}
        for _ in range(repeats):
            elapsed, info = fn()
            times.append(elapsed)
        median = statistics.median(times)
        verdict = "" if target is None else ("meets" if median <= target else "MISSES")
        report.append({"case": name, "median_s": median, "min_s": min(times),
                       "repeats": repeats, "target_s": target, "verdict": verdict, **info})
        target_text = "" if target is None else f"  target {target:.3f} s: {verdict}"
        print(f"{name}\n  median {median:.4f} s (min {min(times):.4f} s, {repeats} runs){target_text}"
              f"\n  {json.dumps(info)}")
    return report


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--json", type=Path, help="also write the report as JSON here")
    parser.add_argument("--no-ensemble", action="store_true",
                        help="skip the ensemble case (dask cluster, about a minute)")
    parser.add_argument("--no-fmu", action="store_true", help="skip the FMU case")
    args = parser.parse_args(argv)
    report = run(list(CASES), args.repeats)
    if not args.no_fmu:
        report.append(fmu_report(max(3, args.repeats // 2)))
    if not args.no_ensemble:
        report.append(ensemble_report())
    if args.json:
        args.json.write_text(json.dumps(report, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
