"""The README's user script runs as printed."""

import re
from pathlib import Path

README = Path(__file__).parents[1] / "README.md"


def test_readme_user_script_runs(capsys):
    script = re.search(r"## A static analysis in ten lines\s+```python\n(.*?)```",
                       README.read_text(), re.S).group(1)
    assert len(script.strip().splitlines()) <= 13
    namespace = {}
    exec(compile(script, str(README), "exec"), namespace)
    tip = namespace["beam"].position(namespace["result"].e, 1.0)
    # 500 N on EI = 175 N m^2: k = 2.9, a large deflection (elastica v/L ~ 0.59).
    assert 0.55 < -tip[1] < 0.65
    assert "accepted load 1" in capsys.readouterr().out
