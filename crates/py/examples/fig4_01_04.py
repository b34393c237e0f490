"""Figs. 4.1–4.4 of the thesis: the guaranteed rate of the consensus estimator (4.61)
against the consensus measure x ∈ [−1, 1], for families of b and c.

The thesis prints the figures without their parameters; the families show their shapes
(the same as the crate example ``rate_bound_curves`` of formation-consensus):

- Fig. 4.1: the sum form (4.62) with b ≥ 0, its minimum at x² < ½ (4.63)–(4.65);
- Fig. 4.2: the sum form with b < 0, its minimum at x² > ½;
- Fig. 4.3: the max form with a weak (a = 0.25) and a strong (a = 2) consensus term: the
  minimum moves towards x = ±1 as a ∝ λ₂ grows (4.66)–(4.68);
- Fig. 4.4: a case where the bound is largest at consensus, x = ±1.

Each curve's worst case is marked.

    python crates/py/examples/fig4_01_04.py [OUTPUT_DIR]
"""

from __future__ import annotations

from _plot import out_dir

import matplotlib.pyplot as plt

from formation import consensus

FIGURES = {
    "4.1": ("sum", [(1.0, 0.0, 0.5), (1.0, 0.25, 0.5), (1.0, 0.5, 1.0), (1.0, 0.5, 2.0)]),
    "4.2": ("sum", [(1.0, -0.25, 0.5), (1.0, -0.5, 1.0), (1.0, -0.75, 1.5)]),
    "4.3": ("max", [(0.25, 1.0, 0.5), (0.25, 1.0, 2.0), (2.0, 1.0, 0.5), (2.0, 1.0, 2.0)]),
    "4.4": ("max", [(0.2, 3.0, 0.5)]),
}

if __name__ == "__main__":
    out = out_dir()
    out.mkdir(parents=True, exist_ok=True)
    for fig_name, (form, families) in FIGURES.items():
        fig, ax = plt.subplots(figsize=(6, 3.8))
        for a, b, c in families:
            x, v, (xw, vw) = consensus.rate_bound_curve(form, a, b, c, 401)
            (line,) = ax.plot(x, v, lw=1.2, label=f"a = {a}, b = {b}, c = {c}")
            ax.plot([xw, -xw], [vw, vw], "o", color=line.get_color(), ms=4)
        ax.set_xlabel("consensus measure x")
        ax.set_ylabel("rate bound")
        ax.set_title(f"Fig. {fig_name}: {form} form of the rate bound (4.61)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = out / f"fig{fig_name.replace('.', '_')}.png"
        fig.savefig(path, dpi=120)
        plt.close(fig)
        print(path)
