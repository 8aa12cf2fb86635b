"""Peak memory of a streamed sweep against its size (a measurement, not a test).

    python benches/memory.py [N_SMALL] [N_LARGE]

Runs `rs.grid(N, keep="pareto")` in a fresh process for each size and prints the peak RSS
of each and their difference: streaming keeps the difference far below what the larger
table would take in memory (about 280 bytes a row for 35 float columns).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile

SCRIPT = (
    "import resource, sys, rbla_sweep as rs\n"
    "rs.grid(float(sys.argv[1]), out=sys.argv[2], keep='pareto', chunk_size=16384)\n"
    "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
)


def peak_kb(n: float, out: str) -> int:
    r = subprocess.run([sys.executable, "-c", SCRIPT, str(n), out], capture_output=True, text=True, check=True)
    return int(r.stdout.strip().splitlines()[-1])


def main() -> None:
    small, large = (float(a) for a in (sys.argv[1:3] if len(sys.argv) > 2 else ("4e4", "4e5")))
    with tempfile.TemporaryDirectory() as tmp:
        a, b = peak_kb(small, f"{tmp}/a"), peak_kb(large, f"{tmp}/b")
    print(f"peak RSS: {small:.0e} designs {a / 1024:.0f} MB, {large:.0e} designs {b / 1024:.0f} MB")
    print(f"growth {(b - a) / 1024:.0f} MB for {large - small:.0f} more designs "
          f"(the larger table alone would be ~{(large * 280) / 2**20:.0f} MB)")


if __name__ == "__main__":
    main()
