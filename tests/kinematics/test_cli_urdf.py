"""``nao-coop urdf`` (cli/urdf.py): the arms with the params file's object, printed or written;
a file that cannot be written or a bad params file is one line, exit 2."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pinocchio as pin
import pytest
from cli_runner import runner

from nao_coop_kinematics.cli.main import main
from nao_coop_kinematics.cli.urdf import suite_urdf

PARAMS = """/**:
  ros__parameters:
    object_mass: 0.45
    object_sides: [0.2, 0.04, 0.06]
"""


run = runner(main)


def object_link(text: str):
    return ET.fromstring(text).find("link[@name='object']")


def test_urdf_prints_a_description_pinocchio_reads(capsys):
    code, out, _ = run(capsys, "urdf")
    assert code == 0
    model = pin.buildModelFromXML(out)
    assert model.existFrame("object") and model.nq == 10
    assert out == suite_urdf()  # config/suite.yaml's object by default


def test_the_params_file_s_object_is_in_it_and_written_to_out(capsys, tmp_path):
    params = tmp_path / "run.yaml"
    params.write_text(PARAMS)
    out = tmp_path / "nao.urdf"
    code, printed, _ = run(capsys, "urdf", "--params-file", str(params), "--out", str(out))
    assert code == 0 and printed == f"wrote {out}\n"
    link = object_link(out.read_text())
    assert float(link.find("inertial/mass").get("value")) == 0.45
    assert float(link.find("inertial/inertia").get("ixx")) == pytest.approx(0.45 / 12 * (0.04**2 + 0.06**2))
    # drawn from hand to hand: the cross-section is the file's two smaller sides
    assert [float(v) for v in link.find("visual/geometry/box").get("size").split()][1:] == [0.04, 0.06]
    assert out.read_text() == suite_urdf(str(params))


def test_no_object_without_mass(tmp_path):
    params = tmp_path / "empty_hands.yaml"
    params.write_text("/**:\n  ros__parameters:\n    object_mass: 0.0\n")
    link = object_link(suite_urdf(str(params)))
    assert link is None or float(link.find("inertial/mass").get("value")) == 0.0


def test_bad_output_or_params_file_is_one_line(capsys, tmp_path):
    code, out, err = run(capsys, "urdf", "--out", str(tmp_path / "missing" / "nao.urdf"))
    assert (code, out) == (2, "") and err.startswith("nao-coop: cannot write ") and err.count("\n") == 1
    bad = tmp_path / "bad.yaml"
    bad.write_text("/**:\n  ros__parameters:\n    object_sides: [0.1, -0.05]\n")
    code, out, err = run(capsys, "urdf", "--params-file", str(bad))
    assert (code, out) == (2, "") and "object_sides" in err and err.count("\n") == 1
    code, out, err = run(capsys, "urdf", "--params-file", str(tmp_path / "absent.yaml"))
    assert (code, out) == (2, "") and "absent.yaml" in err and err.count("\n") == 1


def test_a_described_robots_urdf_is_its_reduced_tree_and_object(capsys, tmp_path):
    out = tmp_path / "baxter.urdf"
    code, printed, err = run(capsys, "--robot", "baxter", "urdf", "--out", str(out))
    assert code == 0 and printed == f"wrote {out}\n", err
    model = pin.buildModelFromXML(out.read_text())
    assert model.existFrame("held_object") and model.nq == 14  # the held joints are fixed origins
    code, _, err = run(capsys, "--robot", "baxter", "urdf", "--params-file", "config/suite.yaml")
    assert code == 2 and "--params-file is the node suite's" in err and err.count("\n") == 1
