"""Shared plotting for the thesis-figure examples (matplotlib, headless)."""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from formation import sim  # noqa: E402


def rates_and_disagreement(scenario: str, rates_fig: str, disagreement_fig: str, out: Path) -> None:
    """Run a bundled scenario; plot Ω components per agent and the disagreement."""
    run = sim.run(scenario)
    out.mkdir(parents=True, exist_ok=True)

    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 6))
    for i, ax in enumerate(axes):
        for k in range(run.agents):
            ax.plot(run.t, run.omega[:, k, i], lw=0.9)
        ax.set_ylabel(f"$\\Omega_{i + 1}$ [rad/s]")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"Fig. {rates_fig}: angular velocity components ({run.law}, {run.agents} agents)")
    fig.tight_layout()
    p1 = out / f"fig{rates_fig.replace('.', '_')}.png"
    fig.savefig(p1, dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(run.t_network, run.disagreement, color="k")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("disagreement")
    ax.set_yscale("log")
    ax.grid(alpha=0.3, which="both")
    ax.set_title(f"Fig. {disagreement_fig}: disagreement function (initial {run.disagreement[0]:.4f})")
    fig.tight_layout()
    p2 = out / f"fig{disagreement_fig.replace('.', '_')}.png"
    fig.savefig(p2, dpi=120)
    plt.close(fig)

    s = run.summary or {}
    print(f"{scenario}: {p1}, {p2}")
    print(f"  disagreement {run.disagreement[0]:.6g} -> {run.disagreement[-1]:.3e};"
          f" settled at {s.get('convergence', {}).get('rate_time')} s")


def out_dir() -> Path:
    return Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd()
