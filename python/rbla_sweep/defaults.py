"""What a run does when it is not told: one home for the defaults of the command line,
spec files and the Python API (``rs.grid``, ``rs.sample``, ``rs.optimize``,
``rs.evaluate_design``, ``rbla-sweep simulate``).

The default answers the question a user has, how much fuel a spring RBLA saves on a car:
the physical model on a measured car. The car is the EPA Test Car List's 2022 Nissan
Altima SR/Platinum (row 421 of the shipped file; docs/measured-cars.md): a mid-size
sedan, the class the thesis sized its design for, among the class's best sellers, at the
class's middle test weight (3,750 lb), and one whose own measured figures the fuel model
predicts within its fleet median error on both hot UDDS (+1.9 %) and HWFET (+2.5 %).
``--model thesis --vehicle thesis-sedan`` reproduces the thesis.

The design space follows the model: the thesis model searches the thesis' ranges and bounds
(docs/model.md section 9), the physical model a space sized to the vehicle and its cycles,
where the load path (gear teeth, the drum's rope) is checked and a best design is stopped by
the vehicle's own limits rather than by the box (rbla_sweep.problem.sizing)."""

from __future__ import annotations

__all__ = ["VEHICLE", "MODEL", "CYCLE", "POLICY", "STRESS_MODEL", "SPACE_OF_MODEL", "CHUNK"]

VEHICLE = "testcar:NISSAN ALTIMA SR/PLATINUM"
MODEL = "physical"
CYCLE = "udds"
POLICY = "lockup"
STRESS_MODEL = "material"
SPACE_OF_MODEL = {"thesis": "thesis", "physical": "sized"}
CHUNK = 1 << 17  # designs a call into the core evaluates: a sweep's chunk, rs.evaluate's batch
