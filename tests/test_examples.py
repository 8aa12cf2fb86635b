"""The example scripts run as the README says."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).parent.parent


def test_thesis_study_runs():
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "thesis_study.py"), "20000"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    lines = [line for line in r.stdout.splitlines() if "%" in line]
    assert lines[0].startswith("thesis: +8.39 %") and len(lines) >= 9
    gain = {line[:44].strip(): float(line[44:].split("%")[0]) for line in lines[1:] if not line.startswith(" ")}
    # the printed design, evaluated as printed under the thesis' own checks, gives the
    # thesis' +8.4% within a few tenths, and fails the stress check
    assert abs(gain["printed design, lockup, thesis checks"] - 8.39) < 0.5
    assert "violations: stress" in next(x for x in lines if x.startswith("printed design, lockup, thesis"))
    # the optimiser's best beats the sample's on the same problem, and stays below the thesis
    assert gain["one spring, lockup (the thesis' device)"] < gain["one spring, lockup, optimised"] < 8.39