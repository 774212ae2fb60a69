"""The README's example runs as printed (the documentation's: tests/test_docs_snippets.py)."""

import re
from pathlib import Path

import numpy as np

from ancf_fem.elastica import elastica_tip_load

README = Path(__file__).parents[1] / "README.md"


def run_readme_script(heading, max_lines=13):
    """Run the python block under ``## heading`` (at most ``max_lines``); return its namespace."""
    script = re.search(rf"## {heading}\s+```python\n(.*?)```", README.read_text(), re.S).group(1)
    assert len(script.strip().splitlines()) <= max_lines
    namespace = {}
    exec(compile(script, str(README), "exec"), namespace)
    return namespace


def test_readme_user_script_runs(capsys):
    namespace = run_readme_script("A static analysis")
    beam = namespace["beam"]
    tip = beam.position(namespace["result"].e, 1.0)
    k = 500.0 / (beam.material.E * beam.section.second_moments[1])  # P L^2 / EI = 2.86
    exact = elastica_tip_load(k)
    # 32 elements, L/h = 100: the demo table gives ~2e-4 L at k = 3 (measured here 2.6e-5 L).
    np.testing.assert_allclose(tip, [1 - exact.tip_shortening, -exact.tip_deflection, 0.0],
                               atol=1e-3)
    assert "accepted load 1" in capsys.readouterr().out
    assert namespace["result"].stability.stable
