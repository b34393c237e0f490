"""Fig. 3.11–3.12 of the thesis: adaptive synchronization with the optimal (half-angle)
norm, (3.67) + symmetric adaptation (3.73), 13 agents on the tree of Fig. 3.10(a)
(1 + 3 + 9 nodes), μ = 5, α = 1, Ω_d = [0, 0, 1] rad/s.

Fig. 3.11: the angular velocity components; within a small neighbourhood of Ω_d after
about 8 s. Fig. 3.12: the disagreement Ψ₂ (3.46) → 0, starting from the thesis's
Ψ₂(0) = 23.1443 (the scenario's seeded initial attitudes reproduce it).

    python crates/py/examples/fig3_11_12.py [OUTPUT_DIR]
"""

from _plot import out_dir, rates_and_disagreement

if __name__ == "__main__":
    rates_and_disagreement("fig3_11_tree13_optimal_adaptive", "3.11", "3.12", out_dir())
