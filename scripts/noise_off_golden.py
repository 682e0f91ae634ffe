#!/usr/bin/python3
"""Writes tests/sim/noise_off_golden.txt: for every planner on two maps, the FNV-1a (64 bit) hash
of the trace `mrpp simulate` writes, without its summary line. Run it with the binary of a
commit from before a change that must leave runs without noise untouched; the test NoiseOff in
tests/sim/test_noise.cpp recomputes the hashes with the current library.

usage: scripts/noise_off_golden.py MRPP_BINARY COMMIT > tests/sim/noise_off_golden.txt
"""
import subprocess
import sys

CASES = [("default", None, 8, 900, 1),
         ("clockhouse", "data/maps/clockhouse_transportation_rowtagged.tmap2", 6, 600, 2)]


def fnv1a(lines):
    h = 0xcbf29ce484222325
    for line in lines:
        for b in line.encode() + b"\n":
            h ^= b
            h = (h * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h


def main():
    binary, commit = sys.argv[1], sys.argv[2]
    planners = [l.split()[0] for l in subprocess.run([binary, "planners"], check=True,
                                                      capture_output=True, text=True).stdout
                .splitlines() if l and not l.startswith(" ")]
    print(f"# noise-off trace hashes (FNV-1a 64, summary line left out) from mrpp at {commit}")
    print("# planner map robots duration seed hash")
    for name, path, robots, duration, seed in CASES:
        for p in planners:
            args = [binary, "simulate", "--planner", p, "--robots", str(robots), "--duration",
                    str(duration), "--seed", str(seed), "--trace", "-"]
            if path:
                args += ["--map", path]
            out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
            lines = [l for l in out.split("\n")[:-1] if not l.startswith('{"type":"summary"')]
            print(f"{p} {name} {robots} {duration} {seed} {fnv1a(lines):016x}")


if __name__ == "__main__":
    main()
