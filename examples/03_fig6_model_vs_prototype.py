"""Fig. 6 of the paper: the prototype cable's response and the scaled model's prediction of it.

Simulates the prototype under the quintic of Table 5 and the model band under the profile of
Table 6 with n trial functions, converts the model's response to prototype scale (Eqs. 7, 8)
and prints the energy error ε of Eq. (64). Usage:

    python examples/03_fig6_model_vs_prototype.py [--modes 30] [--plot fig6.png]
"""

import argparse

from hoistcable.analysis.plots import plot_comparison, save_figure
from hoistcable.analysis.studies.comparison import compare_model_with_prototype
from hoistcable.symbolic import paper_case

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--modes", type=int, default=30)
parser.add_argument("--plot", default=None, help="write Fig. 6 to this PNG file")
args = parser.parse_args()

comparison = compare_model_with_prototype(paper_case(), modes=args.modes)
summary = comparison.summary()
print(f"n = {args.modes}: ε = {comparison.energy_error_percent:.3f} % (paper: 9.2 %)")
print(
    f"prototype energy {summary['prototype_energy_start_J']:.4f} J -> "
    f"{summary['prototype_energy_end_J']:.4f} J, model's prediction "
    f"{summary['predicted_energy_start_J']:.4f} J -> {summary['predicted_energy_end_J']:.4f} J"
)
if args.plot:
    save_figure(plot_comparison(comparison), args.plot, force=True)
    print(f"wrote {args.plot}")

if __name__ == "__main__":
    import matplotlib.pyplot as plt

    plt.show()
