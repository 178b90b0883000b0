"""Refresh the stored outputs of the course notebooks (the only supported way).

Usage: ``PYTHONHASHSEED=0 python scripts/refresh_notebooks.py [notebooks/NN-name.ipynb ...]``
(default: every numbered notebook, in order).  Formats the notebooks with ruff
first, then executes each in a fresh kernel and writes it back atomically.
"""

import subprocess
import sys
from pathlib import Path

from qcar_sym.course.notebooks import course_notebooks, refresh

root = Path(__file__).resolve().parent.parent
paths = [Path(a) for a in sys.argv[1:]] or course_notebooks(root / "notebooks")
subprocess.run([sys.executable, "-m", "ruff", "format", *map(str, paths)], check=True)
refresh(paths)
