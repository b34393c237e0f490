"""Fig. 4.8 and 4.10 of the thesis: two unicycles seek the maximum of
z = 1 − (x−1)² − 1.2 (y−1)² together, (4.118)–(4.120), first meeting (the rendezvous
cost), then reaching (1, 1).

Fig. 4.8: the paths over the field's contours. Fig. 4.10: the coordinates against time.

    python crates/py/examples/fig4_08_10.py [OUTPUT_DIR]
"""

import numpy as np

from _plot import out_dir, plt
from formation import extremum, sim

if __name__ == "__main__":
    out = out_dir()
    out.mkdir(parents=True, exist_ok=True)
    run = sim.run("fig4_08_unicycles2_rendezvous_seeking")
    field = extremum.Field.quadratic(centre=[1.0, 1.0], hessian=[[-2.0, 0.0], [0.0, -2.4]], value=1.0)
    x, y = np.meshgrid(np.linspace(-2.0, 2.0, 101), np.linspace(-2.0, 2.0, 101), indexing="ij")
    z = field.value(np.stack([x.ravel(), y.ravel()], axis=-1)).reshape(x.shape)

    fig, ax = plt.subplots(figsize=(6, 5.5))
    ax.contour(x, y, z, levels=15, colors="0.7", linewidths=0.7)
    for k in range(run.agents):
        ax.plot(run.position[:, k, 0], run.position[:, k, 1], lw=1.0, label=f"agent {k}")
    ax.plot([1.0], [1.0], "kx")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend()
    ax.set_title("Fig. 4.8: trajectories over the field")
    fig.tight_layout()
    fig.savefig(out / "fig4_8.png", dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    for i, ax in enumerate(axes):
        for k in range(run.agents):
            ax.plot(run.t, run.position[:, k, i], lw=0.9)
        ax.set_ylabel(["x [m]", "y [m]"][i])
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Fig. 4.10: components of the positions")
    fig.tight_layout()
    fig.savefig(out / "fig4_10.png", dpi=120)
    plt.close(fig)
    print(f"fig4_08: distance to the source {run.distance[0]:.3f} -> {run.distance[-1]:.3f} m")
