"""Export the prototype cable model at n = 30 as C code and evaluate its compiled Jacobian.

Writes the CasADi-generated C code (the ODE of Eq. 58, its Jacobians with respect to the
state and to θ = (ρ, EI, T0, m_e), the energy of Eq. 61 and an RK4 step), compiles it with
gcc and calls the compiled Jacobian from Python. Usage:

    python examples/05_export_jacobian.py [OUTPUT_FOLDER]
"""

import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np

from hoistcable.symbolic import paper_case
from hoistcable.symbolic.export import THETA_NAMES, theta_of, write_export
from hoistcable.symbolic.simulation import quartic_disturbance

folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("export_prototype_n30")
system = paper_case().prototype
write_export(system, 30, folder, force=True)
source = next(folder.glob("*.c"))
library = folder / "hoistcable_prototype_n30.so"
subprocess.run(
    ["gcc", "-O2", "-fPIC", "-shared", str(source), "-o", str(library), "-lm"], check=True
)

jacobian = ca.external("ode_jac_theta", str(library))
# the state of the initial disturbance (Eq. 62), projected on the first modes
xi = np.linspace(0, 1, 2001)
q0 = np.zeros(30)
q0[0] = np.sqrt(171.0) * np.trapezoid(
    quartic_disturbance(0.068)(xi) * np.sin(np.pi * xi) * np.sqrt(2), xi
)
x = np.concatenate([q0, np.zeros(30)])
J = np.array(jacobian(x, 150.0, -4.0, -0.75, theta_of(system)))  # accelerating upward
print(f"compiled {library}")
print(f"d(xdot)/d(theta) at l = 150 m, a = 0.75 m/s^2: shape {J.shape}")
for k, name in enumerate(THETA_NAMES):
    print(f"  column {name:4}: |d q̈/d {name}| max {np.max(np.abs(J[30:, k])):.4g}")
