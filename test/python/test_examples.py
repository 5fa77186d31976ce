"""The Python examples run as printed and do what they say."""

import subprocess
import sys

from conftest import TOP


def test_the_sorting_cell_sorts_every_workpiece_and_draws_the_cell(tmp_path):
    example = TOP / "examples" / "python" / "sorting_cell.py"
    run = subprocess.run([sys.executable, str(example)], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "sorted:     6 of 6" in run.stdout
    assert run.stdout.rstrip().endswith("All workpieces sorted, no collision")
    for picture in ["python_sorting_cell.svg", "python_sorting_cell_timeline.svg"]:
        assert "</svg>" in (tmp_path / "out" / picture).read_text()
