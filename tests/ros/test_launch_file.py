"""tools/launch_file.py: the suite's launch file read as ``ros2 launch`` reads it, its arguments
and conditions, and anything outside the supported part refused in one line."""

from __future__ import annotations

import os

import pytest
from conftest import REPO
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.tools.launch_file import LaunchFileError, NodeAction, parse_overrides, read_launch
from nao_coop_dynamics.tools.launcher import find_executable

SUITE = REPO / "ros2_ws" / "src" / "nao_coop_dynamics" / "launch" / "suite.launch.xml"
ENV = {"NAO_COOP_CONFIG": "/cfg"}


def read(text: str, overrides=None, environ=ENV):
    return read_launch(text, overrides or {}, environ, lambda p: f"/share/{p}", "test.launch.xml")


def test_the_suite_s_launch_file_starts_installed_nodes_with_the_suite_s_parameters():
    plan = read(SUITE.read_text())
    assert [n.executable for n in plan.nodes] == ["scheme_manager", "kinematics", "scene", "control_loop"]
    for node in plan.nodes:
        find_executable(node.package, node.executable, os.environ["AMENT_PREFIX_PATH"])  # as up finds it
        assert node.params_files == ("/cfg/suite.yaml",)
    assert (REPO / "config" / "suite.yaml").is_file()  # what $(env NAO_COOP_CONFIG) points at
    assert all(n.params[0] == ("robot", "nao_t14") for n in plan.nodes)  # the paper's NAO by default
    assert plan.nodes[-1].params[1:] == (("engine", "mujoco"), ("friction_feedforward", "true"))
    assert plan.nodes[-1].name is None  # a name would rename both of control_loop's nodes


def test_arguments_switch_nodes_on_and_off_and_reach_their_parameters():
    given = {"record": "true", "scene": "false", "bag": "/tmp/b", "engine": "exact", "robot": "baxter"}
    plan = read(SUITE.read_text(), given)
    assert [n.executable for n in plan.nodes] == ["recorder", "scheme_manager", "kinematics", "control_loop"]
    assert ("output", "/tmp/b") in plan.nodes[0].params and plan.nodes[-1].params[1] == ("engine", "exact")
    assert all(n.params[0] == ("robot", "baxter") for n in plan.nodes)
    assert plan.nodes[0].ros_args() == [
        "--ros-args", "--params-file", "/cfg/suite.yaml", "-p", "robot:=baxter", "-p", "output:=/tmp/b"
    ]  # fmt: skip


@given(st.text(st.characters(codec="ascii", exclude_characters="$()<>&\"'\x00"), max_size=20))
def test_a_value_given_reaches_the_node_as_given(value):
    text = '<launch><arg name="a" default="x"/><node pkg="p" exec="e"><param name="k" value="$(var a)"/></node>'
    text += "</launch>"
    (node,) = read(text, {"a": value}).nodes
    assert node.params == (("k", value),)


def test_substitutions():
    text = (
        '<launch><arg name="a" default="$(env HOME_X fallback)"/>'
        '<node pkg="p" exec="e" name="n_$(var a)"><param from="$(find-pkg-share p)/x.yaml"/></node></launch>'
    )
    (node,) = read(text).nodes
    assert node == NodeAction("p", "e", "n_fallback", ("/share/p/x.yaml",), ())
    assert node.ros_args()[:3] == ["--ros-args", "-r", "__node:=n_fallback"]
    assert read(text, environ={"HOME_X": "h"}).nodes[0].name == "n_h"


@pytest.mark.parametrize(
    "text, overrides, fragment",
    [
        ("<launch><node", {}, "not XML"),
        ("<robot/>", {}, "root element is <robot>"),
        ('<launch><include file="x"/></launch>', {}, "<include> is not supported"),
        ('<launch><node pkg="p"/></launch>', {}, "needs pkg and exec"),
        ('<launch><node pkg="p" exec="e" namespace="x"/></launch>', {}, "attribute 'namespace'"),
        ('<launch><node pkg="p" exec="e"><remap from="a" to="b"/></node></launch>', {}, "<remap> is not supported"),
        ('<launch><node pkg="p" exec="e"><param name="a"/></node></launch>', {}, "needs from="),
        ('<launch><node pkg="p" exec="e" if="$(var x)"/></launch>', {}, "$(var x) is not a declared argument"),
        ('<launch><arg name="x" default="maybe"/><node pkg="p" exec="e" if="$(var x)"/></launch>', {}, "not true"),
        ('<launch><arg name="x"/></launch>', {}, "argument x is required"),
        ('<launch><arg name="x" default="$(env NOPE_NOT_SET)"/></launch>', {}, "NOPE_NOT_SET is not set"),
        ('<launch><arg name="x" default="$(command ls)"/></launch>', {}, "$(command ls) is not supported"),
        ('<launch><arg name="x" default="1"/></launch>', {"y": "2"}, "'y' is not declared by test.launch.xml"),
    ],
)
def test_what_is_not_supported_is_one_line_naming_it(text, overrides, fragment):
    with pytest.raises(LaunchFileError) as error:
        read(text, overrides)
    assert fragment in str(error.value) and "\n" not in str(error.value)


def test_unless_and_if_conditions():
    text = (
        '<launch><arg name="on" default="true"/>'
        '<node pkg="p" exec="a" if="$(var on)"/><node pkg="p" exec="b" unless="$(var on)"/></launch>'
    )
    assert [n.executable for n in read(text).nodes] == ["a"]
    assert [n.executable for n in read(text, {"on": "0"}).nodes] == ["b"]


def test_overrides_parse_as_ros2_launch_takes_them():
    assert parse_overrides(["a:=1", "b:=x:=y", "c:="]) == {"a": "1", "b": "x:=y", "c": ""}
    for bad in ("a=1", ":=1", "a"):
        with pytest.raises(LaunchFileError, match="expected NAME:=VALUE"):
            parse_overrides([bad])
