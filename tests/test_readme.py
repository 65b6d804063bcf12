"""The README's Python tour runs as written (so that a newcomer's first copy-paste works)."""

import re
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_blocks_run_in_order():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert len(blocks) >= 4  # geometry, stiffness, vibration, analysis
    namespace: dict = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the reference pinion's documented foundation-fit warning
        for block in blocks:
            exec(compile(block, str(README), "exec"), namespace)
    # The tour's stated numbers (docs/geometry.md, issue 2 note): form radius and contact ratio.
    assert abs(namespace["pinion"].form_radius - 21.707e-3) < 1e-6
    assert abs(namespace["pair"].contact_ratio - 1.7118) < 1e-4
