"""Fig. 4.19–4.21 of the thesis: motion camouflage by extremum seeking (Fig. 4.18). The
chaser seeks on the index I (4.131) with its heading dither and captures the evader,
which turns at sin(0.001 t), a plan the chaser does not know.

Fig. 4.19: the paths. Fig. 4.20: I against time. Fig. 4.21: the distance against time.

    python crates/py/examples/fig4_19_21.py [OUTPUT_DIR]
"""

from _plot import out_dir, plt
from formation import sim

if __name__ == "__main__":
    out = out_dir()
    out.mkdir(parents=True, exist_ok=True)
    run = sim.run("fig4_19_camouflage_seeking")
    fig, ax = plt.subplots(figsize=(7, 5))
    for k, name in enumerate(["chaser", "evader"]):
        ax.plot(run.position[:, k, 0], run.position[:, k, 1], lw=1.0, label=name)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend()
    ax.set_title("Fig. 4.19: paths of the evader and the chaser")
    fig.tight_layout()
    fig.savefig(out / "fig4_19.png", dpi=120)
    plt.close(fig)
    for number, metric, label in [("4.20", "index", "I"), ("4.21", "distance", "distance [m]")]:
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.plot(run.t_network, getattr(run, metric), color="k", lw=0.8)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.set_title(f"Fig. {number}: {label} against time")
        fig.tight_layout()
        fig.savefig(out / f"fig{number.replace('.', '_')}.png", dpi=120)
        plt.close(fig)
    captured = run.t_network[run.captured > 0.5]
    print(f"fig4_19: captured at {captured[0]:.1f} s" if len(captured) else "fig4_19: not captured")
