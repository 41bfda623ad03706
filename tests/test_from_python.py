"""The README's "From Python" block runs as it stands, and says what it claims."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_the_readme_python_block_runs_and_prints_what_it_claims(capsys):
    text = README.read_text()
    section = text[text.index("## From Python"):text.index("## Design notes")]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    namespace = {}
    exec(compile(code, "README.md (From Python)", "exec"), namespace)
    assert "2304 particles, h = 3.5" in capsys.readouterr().out
    assert abs(namespace["time"][-1] - 1.0) < 1e-12  # the override and the variant both took
    assert namespace["kinetic"][0] == 0.0 and namespace["kinetic"][-1] > 1.0  # the sheared box drives a flow
    assert abs(namespace["momentum"][-1]) < 1e-10  # antisymmetric pair forces keep the momentum [book 3.9]
