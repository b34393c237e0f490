"""The thesis-figure examples run and write their figures."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.mark.parametrize(
    ("script", "figures"),
    [
        ("fig3_06_07.py", ["fig3_6.png", "fig3_7.png"]),
        ("fig3_11_12.py", ["fig3_11.png", "fig3_12.png"]),
        ("fig4_01_04.py", ["fig4_1.png", "fig4_2.png", "fig4_3.png", "fig4_4.png"]),
        ("fig4_08_10.py", ["fig4_8.png", "fig4_10.png"]),
        ("fig4_19_21.py", ["fig4_19.png", "fig4_20.png", "fig4_21.png"]),
    ],
)
def test_example_writes_its_figures(tmp_path, script, figures):
    pytest.importorskip("matplotlib")
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / script), str(tmp_path)], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stderr
    for name in figures:
        png = tmp_path / name
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
