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
    # the optimiser's best beats the sample's on the same problem
    assert gain["one spring, lockup (the thesis' device)"] < gain["one spring, lockup, optimised"]

def test_camry_example_draws_both_traces(tmp_path):
    out = tmp_path / "camry.png"
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "camry.py"), str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 10_000
    lines = [x for x in r.stdout.splitlines() if x.startswith("  ") and "predicted" in x]
    assert [x.split()[0] for x in lines] == ["hot_udds", "hwfet_x2"]


def test_fit_script_evaluates_the_shipped_calibration():
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "fit_fuel.py"), "--evaluate"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    rows = {x.split()[0]: x for x in r.stdout.splitlines() if x.split() and x.split()[0] in ("udds", "hwfet", "us06")}
    assert set(rows) == {"udds", "hwfet", "us06"}
    assert r.stdout.count("skipped:") == 2  # the two rows without a real engine speed per vehicle speed
