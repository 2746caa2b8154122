"""Design a scaled laboratory model for a band of your choice (Sec. 4, Eqs. 10-14).

The paper's steel band (12.7 mm x 0.38 mm, 207 GPa) is the default; pass another band,
model height and drive speed to see which pi groups still match the prototype:

    python examples/01_design_scaled_model.py --width-mm 12.7 --thickness-mm 0.2 \\
        --density 8900 --modulus-GPa 110    # a thinner copper band
"""

import argparse

from hoistcable.symbolic import Band, paper_case
from hoistcable.symbolic.pigroups import compare_pi_groups
from hoistcable.symbolic.scaling import Similarity, fully_scaled_design, practical_design

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--width-mm", type=float, default=12.7)
parser.add_argument("--thickness-mm", type=float, default=0.38)
parser.add_argument("--density", type=float, default=8122.0, help="kg/m^3 (paper: 8122)")
parser.add_argument("--modulus-GPa", type=float, default=207.0)
parser.add_argument("--height-m", type=float, default=2.51, help="model's l0 (paper: 2.51 m)")
parser.add_argument("--speed", type=float, default=3.53, help="model's v_max in m/s")
parser.add_argument("--car-mass", type=float, default=1.17, help="model car mass in kg")
args = parser.parse_args()

prototype = paper_case().prototype
band = Band(
    width_m=args.width_mm * 1e-3,
    thickness_m=args.thickness_mm * 1e-3,
    youngs_modulus_Pa=args.modulus_GPa * 1e9,
)
rho = band.linear_density_kg_m(args.density)
EI = band.bending_stiffness_N_m2

fully = fully_scaled_design(prototype, linear_density_kg_m=rho, bending_stiffness_N_m2=EI)
model = practical_design(
    prototype,
    linear_density_kg_m=rho,
    bending_stiffness_N_m2=EI,
    initial_length_m=args.height_m,
    max_velocity_m_s=args.speed,
    car_mass_kg=args.car_mass,
)
similarity = Similarity.between(prototype, model)

print(f"band: ρ = {rho:.4g} kg/m, EI = {EI:.4g} N m^2")
print(
    f"fully scaled model (Eqs. 11-13): l0 = {fully.initial_length_m:.1f} m, "
    f"T0 = {fully.nominal_tension_N:.1f} N, m_e = {fully.car_mass_kg:.2f} kg"
)
print(
    f"practical model (Eq. 14): l0 = {model.initial_length_m:.2f} m, "
    f"T0 = {model.nominal_tension_N:.1f} N, a_max = {model.max_acceleration_m_s2:.1f} m/s^2, "
    f"38 s of prototype = {similarity.to_model('time', 38.0):.3f} s of model"
)
print(f"\n{'group':6}{'prototype':>12}{'model':>12}{'ratio':>10}  matched")
for row in compare_pi_groups(prototype.elevator, model):
    flag = "yes" if row.matched else "NO"
    print(f"{row.name:6}{row.prototype:12.4g}{row.model:12.4g}{row.ratio:10.4g}  {flag}")
