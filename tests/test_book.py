"""The HTML book: built by the command, opened in headless Chromium, figures present."""

import base64
import io
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from qcar_sym.book import NotebookFailed, build
from qcar_sym.course import COURSE

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.fixture(scope="module")
def book(tmp_path_factory):
    out = tmp_path_factory.mktemp("book")
    code = subprocess.run(
        [sys.executable, "-m", "qcar_sym", "book", "--out", str(out), "--notebooks", str(ROOT / "notebooks")],
        capture_output=True,
        text=True,
        timeout=900,
        env={**os.environ, "PYTHONHASHSEED": "0"},
    )
    assert code.returncode == 0, code.stderr[-2000:]
    return out


def dom(path: Path, tmp_path: Path) -> str:
    if CHROMIUM is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is required in CI (.ci/run installs it)")
        pytest.skip("chromium not installed (apt-get install chromium)")
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={tmp_path / 'profile'}",
        "--virtual-time-budget=3000",
        "--dump-dom",
    ]
    res = subprocess.run([CHROMIUM, *flags, path.as_uri()], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    return res.stdout


def test_index_links_every_notebook_and_shows_the_table(book, tmp_path):
    html = dom(book / "index.html", tmp_path)
    for name, _ in COURSE:
        href = name.replace(".ipynb", ".html")
        assert f'href="{href}"' in html
        assert (book / href).exists()
    assert "Paper reproduction table" in html
    rows = re.findall(r'<tr class="(reproduced|paper-error|not-reproducible)"', html)
    assert len(rows) > 50 and {"reproduced", "paper-error"} <= set(rows)
    assert (book / "reproduction.json").exists() and (book / "reproduction.md").exists()


def test_a_notebook_page_shows_its_figures(book, tmp_path):
    from PIL import Image

    html = dom(book / "02-modes-and-poles.html", tmp_path)
    assert "Natural frequencies, mode shapes, poles three ways" in html
    images = re.findall(r'<img[^>]+src="data:image/png;base64,([^"]+)"', html)
    assert images, "the page has no figures"
    img = Image.open(io.BytesIO(base64.b64decode(images[0])))
    assert img.size[0] > 300 and img.size[1] > 100


def test_a_failing_notebook_fails_the_build_naming_it_and_the_cell(tmp_path):
    nb = nbformat.v4.new_notebook(
        cells=[nbformat.v4.new_code_cell("x = 1"), nbformat.v4.new_code_cell("raise ValueError('boom')")]
    )
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    folder = tmp_path / "nbs"
    folder.mkdir()
    nbformat.write(nb, folder / COURSE[0][0])
    with pytest.raises(NotebookFailed, match=r"00-overview\.ipynb: cell 1 failed: .*boom"):
        build(tmp_path / "out", folder, log=lambda *_: None)
    res = subprocess.run(
        [sys.executable, "-m", "qcar_sym", "book", "--out", str(tmp_path / "o2"), "--notebooks", str(folder)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert res.returncode == 1 and "00-overview.ipynb: cell 1 failed" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
