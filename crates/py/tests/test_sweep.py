"""formation.sim.sweep and Run.to_pandas: data frames of sweeps and runs, and the
Parquet files of ``formation sweep`` and ``formation export`` read back by pandas and
polars."""

import os
import shutil
import subprocess
import textwrap
from pathlib import Path

import numpy as np
import pytest

import formation
from formation import sim

pd = pytest.importorskip("pandas")

SMALL = textwrap.dedent(
    """\
    name = "small"
    seed = 5
    duration = 0.4
    step = 0.01

    [agents]
    kind = "rigid_body"
    count = 4
    inertia = { kind = "principal", values = [1.0, 1.5, 2.0] }
    attitude = { kind = "uniform" }

    [graph]
    kind = "ring"

    [law]
    kind = "optimal_norm_adaptive"
    mu = 5.0
    alpha = 1.0
    """
)

REPO = Path(__file__).resolve().parents[3]
GRID = {"law.mu": [1, 2, 5, 10], "law.alpha": [0.5, 1.0, 2.0, 4.0]}


def cli() -> str:
    """The command-line simulator (``FORMATION_CLI``, else built with cargo)."""
    exe = os.environ.get("FORMATION_CLI")
    if exe:
        return exe
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("no cargo to build the formation command (set FORMATION_CLI)")
    subprocess.run(
        [cargo, "build", "--release", "-q", "-p", "formation-sim", "--bin", "formation"], cwd=REPO, check=True
    )
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return str(target / "release" / "formation")


def test_a_sweep_is_one_row_per_run_and_the_same_on_one_and_two_workers():
    one = sim.sweep(SMALL, grid=GRID, seeds=3, workers=1)
    two = sim.sweep(SMALL, grid=GRID, seeds=3, workers=2)
    assert isinstance(one, pd.DataFrame)
    assert len(one) == 48
    assert list(one.columns[:4]) == ["grid", "seed", "law.mu", "law.alpha"]
    pd.testing.assert_frame_equal(one, two, check_exact=True)
    assert list(one["seed"][:3]) == [5, 6, 7]
    assert list(one["law.mu"][::12]) == [1.0, 2.0, 5.0, 10.0]
    assert one["disagreement_final"].nunique() > 1


def test_set_applies_to_every_run_and_a_bad_path_names_the_nearest_key():
    df = sim.sweep(SMALL, seeds=2, set={"duration": 0.2, "seed": 11})
    assert list(df["seed"]) == [11, 12]
    assert (df["steps"] == 20).all()
    with pytest.raises(formation.ScenarioError, match=r"law\.muu.*did you mean `law\.mu`"):
        sim.sweep(SMALL, grid={"law.muu": [1, 2]})


def test_a_sweep_as_a_polars_frame():
    pl = pytest.importorskip("polars")
    df = sim.sweep(SMALL, grid={"law.mu": [1, 2]}, seeds=2, frame="polars")
    assert isinstance(df, pl.DataFrame)
    assert df.height == 4
    assert df.columns[:3] == ["grid", "seed", "law.mu"]


def test_the_sweep_parquet_reads_back_in_pandas_and_polars_as_the_csv(tmp_path):
    pytest.importorskip("pyarrow")
    pl = pytest.importorskip("polars")
    scenario = tmp_path / "small.toml"
    scenario.write_text(SMALL, encoding="utf-8")
    csv, parquet = tmp_path / "s.csv", tmp_path / "s.parquet"
    subprocess.run(
        [
            cli(),
            "sweep",
            str(scenario),
            "--seeds",
            "3",
            "--grid",
            "law.mu=1,2,5,10",
            "--grid",
            "law.alpha=0.5,1,2,4",
            "--csv",
            str(csv),
            "--parquet",
            str(parquet),
        ],
        check=True,
        capture_output=True,
    )
    from_csv = pd.read_csv(csv)
    from_parquet = pd.read_parquet(parquet)
    assert len(from_parquet) == 48
    assert list(from_parquet.columns) == list(from_csv.columns)
    for column in from_csv.columns:
        np.testing.assert_array_equal(
            from_parquet[column].to_numpy(dtype=float), from_csv[column].to_numpy(dtype=float)
        )
    # The same numbers as the sweep from Python.
    frame = sim.sweep(SMALL, grid=GRID, seeds=3)
    np.testing.assert_array_equal(
        frame["disagreement_final"].to_numpy(), from_parquet["disagreement_final"].to_numpy()
    )
    polars = pl.read_parquet(parquet)
    assert polars.height == 48
    assert polars.columns == list(from_csv.columns)
    assert polars["rate_time"].null_count() == int(from_csv["rate_time"].isna().sum())


def test_run_to_pandas_is_one_row_per_agent_sample_like_the_export(tmp_path):
    pytest.importorskip("pyarrow")
    record = tmp_path / "run.mcap"
    run = sim.run(SMALL, record=record)
    df = run.to_pandas()
    assert len(df) == int(run.alive.sum())
    assert list(df.columns[:2]) == ["agent", "time"]
    assert f"state.{run.state_names[0]}" in df.columns
    network = run.to_pandas("network")
    assert len(network) == run.t_network.shape[0]
    assert "disagreement" in network.columns

    out = tmp_path / "export.parquet"
    subprocess.run([cli(), "export", str(record), "--parquet", str(out)], check=True, capture_output=True)
    exported = pd.read_parquet(out)
    assert len(exported) == len(df)
    for column in df.columns:
        np.testing.assert_array_equal(exported[column].to_numpy(), df[column].to_numpy())
    csv_dir = tmp_path / "csv"
    subprocess.run([cli(), "export", str(record), "--csv", str(csv_dir)], check=True, capture_output=True)
    assert len(pd.read_csv(csv_dir / "agents.csv")) == len(df)
    assert len(pd.read_csv(csv_dir / "network.csv")) == len(network)
