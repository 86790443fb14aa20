"""``nao-coop draw`` (cli/draw.py): the arms in three views written to a picture file; its
format from the suffix; a directory, an unknown format or a file that cannot be written is one
line, exit 2, and nothing written."""

from __future__ import annotations

import pytest
from cli_runner import runner

from nao_coop_kinematics.cli.draw import PICTURE_FORMATS, picture_path
from nao_coop_kinematics.cli.main import main
from nao_coop_kinematics.cli.support import UsageError

Q = ["0.1", "0.5", "0.2", "0.8", "0", "0.1", "2.5", "-0.2", "-0.8", "0"]


run = runner(main)


@pytest.mark.parametrize("name", ["arms.png", "arms.PDF", "a.b.svg", "arms.jpeg"])
def test_a_picture_file_of_a_known_format_is_taken(tmp_path, name):
    assert picture_path(str(tmp_path / name)) == tmp_path / name
    assert {".png", ".pdf", ".svg"} <= set(PICTURE_FORMATS)


@pytest.mark.parametrize("name, fragment", [("arms.bmp", "'.bmp'"), ("arms", "'(none)'")])
def test_an_unknown_format_names_the_known_ones(tmp_path, name, fragment):
    with pytest.raises(UsageError, match="unsupported picture format") as error:
        picture_path(str(tmp_path / name))
    assert fragment in str(error.value) and all(f in str(error.value) for f in PICTURE_FORMATS)


def test_a_directory_is_refused_with_a_file_name_to_give(tmp_path):
    with pytest.raises(UsageError, match=f"--out {tmp_path} is a directory: give a file name such as"):
        picture_path(str(tmp_path))


def test_draw_writes_a_png(tmp_path, capsys):
    out = tmp_path / "arms.png"
    code, printed, _ = run(capsys, "draw", "--q", *Q, "--out", str(out), "--title", "a title")
    assert code == 0 and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and printed == f"wrote {out}\n"
    code, _, err = run(capsys, "draw", "--q", *Q, "--out", str(tmp_path / "missing" / "x.png"))
    assert code == 2 and "cannot write" in err


def test_draw_with_a_scheme_and_its_bad_outputs(tmp_path, capsys):
    out = tmp_path / "arms.svg"
    code, _, _ = run(capsys, "draw", "--q", *Q, "--scheme", "41", "--out", str(out))
    assert code == 0 and b"<svg" in out.read_bytes()[:400]
    code, _, err = run(capsys, "draw", "--q", *Q, "--out", str(tmp_path))
    assert code == 2 and "is a directory" in err and not (tmp_path / ".png").exists()
    code, _, err = run(capsys, "draw", "--q", *Q, "--out", str(tmp_path / "arms.bmp"))
    assert code == 2 and "unsupported picture format" in err
    code, _, err = run(capsys, "draw", "--q", *Q, "--scheme", "nonsense", "--out", str(out))
    assert code == 2 and err.count("\n") == 1


def test_draw_warns_about_angles_outside_nao_ranges(tmp_path, capsys):
    far = ["3.0"] + Q[1:]
    code, _, err = run(capsys, "draw", "--q", *far, "--grasp", *far, "--out", str(tmp_path / "a.png"))
    assert code == 0 and "outside NAO's range" in err


def test_the_box_follows_the_params_file(tmp_path, capsys):
    """With the object (the default params file) the picture has more drawn than without."""
    empty = tmp_path / "no_object.yaml"
    empty.write_text("/**:\n  ros__parameters:\n    object_mass: 0.0\n")
    with_box, without = tmp_path / "box.svg", tmp_path / "none.svg"
    assert run(capsys, "draw", "--q", *Q, "--out", str(with_box))[0] == 0
    assert run(capsys, "draw", "--q", *Q, "--out", str(without), "--params-file", str(empty))[0] == 0
    assert with_box.read_text().count("<path") > without.read_text().count("<path")
