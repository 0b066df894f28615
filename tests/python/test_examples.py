"""The examples of examples/python at a few steps each: they run, and their parameter error falls."""
import os
import re
import subprocess
import sys

import pytest

from conftest import SOURCE


@pytest.mark.parametrize("script, steps", [("texture_recovery.py", 30), ("shadow_translation.py", 20),
                                           ("mesh_optimisation.py", 20)])
def test_example_reduces_its_parameter_error(script, steps):
    run = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "python", script), str(steps)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    errors = [float(e) for e in re.findall(r": ([0-9.]+)$", run.stdout, re.M)]
    assert len(errors) == 2, run.stdout
    assert errors[1] < 0.9 * errors[0], run.stdout
