"""Fig. 3.6–3.7 of the thesis: adaptive synchronization with the trace error,
(3.13) + (3.20), three agents on the complete graph, μ = 5, α = 1, Ω_d = [0, 0, 1] rad/s.

Fig. 3.6: the angular velocity components of every agent; Ω₃ → 1 after about 2 s.
Fig. 3.7: the disagreement (3.177) Ψ = Σᵢ Σⱼ tr(I − RᵢᵀRⱼ) → 0.

    python crates/py/examples/fig3_06_07.py [OUTPUT_DIR]
"""

from _plot import out_dir, rates_and_disagreement

if __name__ == "__main__":
    rates_and_disagreement("fig3_06_complete3_trace_adaptive", "3.6", "3.7", out_dir())
