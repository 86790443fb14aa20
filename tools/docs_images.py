"""Regenerate the pictures the docs show (``make docs-images``); tests never write them.

Each picture is made by the command its caption names, from the committed sample bag and study
runs, so a change to the drawing code shows in the docs after one ``make docs-images``:

- docs/img/report.png: the study report page in headless chromium, hovered, as
  tests/dynamics/test_report_browser.py drives it (that test, told where to save it);
- docs/visualisation/arms_three_views.png: ``nao-coop draw`` (docs/visualisation.md);
- docs/visualisation/sample_lockstep.gif and render_frame.png (its middle frame):
  ``nao-coop render bags/sample_lockstep --fps 8``;
- docs/visualisation/demo_plot.png: the demo plot of the sample bag.

Usage: ``python tools/docs_images.py [--out-dir DIR]`` (default: the repository's docs/).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[1]
SAMPLE = REPO / "bags" / "sample_lockstep"
# the configuration of docs/visualisation.md's three views (NAO angles, rad)
THREE_VIEWS_Q = ["0.2", "-0.25", "1.3", "1.2", "0.0", "0.2", "0.25", "-1.3", "-1.2", "0.0"]


def report_screenshot(path: pathlib.Path) -> None:
    """The report page's screenshot, taken by its browser test (which fails on a broken page)."""
    env = dict(os.environ, NAO_COOP_REPORT_SCREENSHOT=str(path))
    test = REPO / "tests" / "dynamics" / "test_report_browser.py"
    subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(test)], env=env, check=True)
    if not path.is_file():  # the test was skipped (no chromium or no Playwright): it says why above
        raise SystemExit(f"docs_images: {path} not written")


def nao_coop(*argv: str) -> None:
    from nao_coop_dynamics.cli.main import main

    if main(list(argv)) != 0:
        raise SystemExit(f"docs_images: nao-coop {' '.join(argv)} failed")


def middle_frame(gif: pathlib.Path, png: pathlib.Path) -> None:
    from PIL import Image

    with Image.open(gif) as animation:
        animation.seek(animation.n_frames // 2)
        animation.convert("RGB").save(png)


def demo_plot(path: pathlib.Path) -> None:
    from nao_coop_dynamics.bags.reader import read_messages
    from nao_coop_dynamics.cli.demo import plot_run

    plot_run(list(read_messages(SAMPLE)), path)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out-dir", type=pathlib.Path, default=REPO / "docs", help="where docs/ is (default: ours)")
    out = parser.parse_args(argv).out_dir
    (out / "img").mkdir(parents=True, exist_ok=True)
    pictures = out / "visualisation"
    pictures.mkdir(parents=True, exist_ok=True)
    report_screenshot(out / "img" / "report.png")
    views, gif = pictures / "arms_three_views.png", pictures / "sample_lockstep.gif"
    nao_coop("draw", "--angles", "nao", "--q", *THREE_VIEWS_Q, "--scheme", "4", "--out", str(views))
    nao_coop("render", str(SAMPLE), "--out", str(gif), "--fps", "8")
    middle_frame(gif, pictures / "render_frame.png")
    demo_plot(pictures / "demo_plot.png")
    print(f"wrote {out / 'img' / 'report.png'}, {pictures}/render_frame.png and demo_plot.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
