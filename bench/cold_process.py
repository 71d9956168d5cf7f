#!/usr/bin/env python3
"""CPU time of whole pistonopt processes: runs a command N times (default 41)
and prints the median and quartiles of each child's user + system time, read
from wait4 (microsecond resolution). With several binaries, their runs
alternate, so that a change in the machine's load affects them alike.

    bench/cold_process.py [--runs N] BINARY... -- ARGS...
    bench/cold_process.py build/pistonopt -- simulate configs/base.toml --set numerics.grid=thesis
"""
import os
import statistics
import sys


def child_cpu_s(command):
    pid = os.fork()
    if pid == 0:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.dup2(null, 2)
        os.execv(command[0], command)
    _, status, usage = os.wait4(pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(command)} failed (exit {os.waitstatus_to_exitcode(status)})")
    return usage.ru_utime + usage.ru_stime


def main():
    argv = sys.argv[1:]
    runs = 41
    if argv[:1] == ["--runs"]:
        runs, argv = int(argv[1]), argv[2:]
    if "--" not in argv or argv.index("--") == 0:
        raise SystemExit(__doc__)
    binaries, args = argv[: argv.index("--")], argv[argv.index("--") + 1 :]
    times = {binary: [] for binary in binaries}
    for _ in range(runs):
        for binary in binaries:
            times[binary].append(child_cpu_s([binary, *args]))
    for binary, values in times.items():
        q = statistics.quantiles(values, n=4)
        print(f"{binary}: median {1e3 * statistics.median(values):.1f} ms CPU "
              f"(quartiles {1e3 * q[0]:.1f}-{1e3 * q[2]:.1f} ms, {len(values)} runs)")


if __name__ == "__main__":
    main()
