#!/usr/bin/env python3
"""CPU time of whole pistonopt processes: runs a command N times (default 41)
and prints the median and quartiles of each child's user + system time, read
from wait4 (microsecond resolution). With several binaries, their runs
alternate, so that a change in the machine's load affects them alike.

With --ratio the command is a `simulate ... --json`: each run's process CPU is
divided by the simulation's own time in that process (the summary's
wall_time_s), and the median of that ratio is printed too. --save FILE writes
every run's figures as JSON (bench/baselines/cold_process.json).

    bench/cold_process.py [--runs N] [--ratio] [--save FILE] BINARY... -- ARGS...
    bench/cold_process.py --ratio build/pistonopt -- simulate configs/base.toml \
        --set numerics.grid=thesis --json
"""
import json
import os
import statistics
import sys
import tempfile


def child_cpu_s(command):
    """The child's CPU seconds and what it printed on stdout."""
    with tempfile.TemporaryFile() as out:
        pid = os.fork()
        if pid == 0:
            null = os.open(os.devnull, os.O_WRONLY)
            os.dup2(out.fileno(), 1)
            os.dup2(null, 2)
            os.execv(command[0], command)
        _, status, usage = os.wait4(pid, 0)
        if os.waitstatus_to_exitcode(status) != 0:
            raise SystemExit(f"{' '.join(command)} failed (exit {os.waitstatus_to_exitcode(status)})")
        out.seek(0)
        return usage.ru_utime + usage.ru_stime, out.read()


def main():
    argv = sys.argv[1:]
    runs, ratio, save = 41, False, None
    while argv[:1] in (["--runs"], ["--ratio"], ["--save"]):
        if argv[0] == "--ratio":
            ratio, argv = True, argv[1:]
        elif argv[0] == "--save":
            save, argv = argv[1], argv[2:]
        else:
            runs, argv = int(argv[1]), argv[2:]
    if "--" not in argv or argv.index("--") == 0:
        raise SystemExit(__doc__)
    binaries, args = argv[: argv.index("--")], argv[argv.index("--") + 1 :]
    times = {binary: [] for binary in binaries}
    ratios = {binary: [] for binary in binaries}
    for _ in range(runs):
        for binary in binaries:
            cpu_s, out = child_cpu_s([binary, *args])
            times[binary].append(cpu_s)
            if ratio:
                ratios[binary].append(cpu_s / json.loads(out)["wall_time_s"])
    for binary, values in times.items():
        q = statistics.quantiles(values, n=4)
        line = (f"{binary}: median {1e3 * statistics.median(values):.1f} ms CPU "
                f"(quartiles {1e3 * q[0]:.1f}-{1e3 * q[2]:.1f} ms, {len(values)} runs)")
        if ratio:
            r = statistics.quantiles(ratios[binary], n=4)
            line += (f"; process / simulation: median {statistics.median(ratios[binary]):.2f} "
                     f"(quartiles {r[0]:.2f}-{r[2]:.2f})")
        print(line)
    if save:
        with open(save, "w") as out:
            json.dump({"arguments": args, "runs": runs,
                       "cpu_s": times, "process_over_simulation": ratios if ratio else None},
                      out, indent=1)
            out.write("\n")


if __name__ == "__main__":
    main()
