"""The parameter tables of docs/nodes.md, generated from the nodes' schemas. Pure.

Each table sits between ``<!-- parameters:NODE -->`` and ``<!-- /parameters:NODE -->``;
:func:`replace_tables` rewrites what is between them (``tools/generate_parameters.py``).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

from nao_coop_kinematics.runtime.parameter_schema import ParameterSpec, ResolvedSchema


def begin_marker(node: str) -> str:
    return f"<!-- parameters:{node} -->"


def end_marker(node: str) -> str:
    return f"<!-- /parameters:{node} -->"


def _value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)  # 400.0: a double, as a params file must write it
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    return str(value)


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def parameter_row(spec: ParameterSpec, shared: bool) -> str:
    """One row: name, type, default, checks, read-only, description."""
    default = "set by the node" if spec.default_from_node else f"`{_cell(_value(spec.default))}`"
    name = f"`{spec.name}`" + (" (shared)" if shared else "")
    read_only = "yes" if spec.read_only else ""
    cells = [name, spec.type, default, _cell(spec.constraints), read_only, _cell(spec.description)]
    return "| " + " | ".join(cells) + " |"


def parameter_table(schema: ResolvedSchema, shared_names: frozenset[str] | set[str] = frozenset()) -> str:
    """A node's parameters as a markdown table, in declaration order.

    Args:
        schema: the node's schema, resolved for the robot the docs show.
        shared_names: the parameters of the shared schema, marked as such.

    Returns:
        The table, without a trailing newline.
    """
    rows = [parameter_row(spec, spec.name in shared_names) for spec in schema.parameters]
    head = "| parameter | type | default | checks | read-only | description |\n|---|---|---|---|---|---|"
    return "\n".join([head, *rows])


def replace_between(text: str, begin: str, end: str, table: str) -> str:
    """``text`` with ``table`` between the markers ``begin`` and ``end`` (the first pair).

    Raises:
        ValueError: the markers are missing, naming them.
    """
    pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.DOTALL)
    if not pattern.search(text):
        raise ValueError(f"no {begin} ... {end} markers")
    return pattern.sub(lambda _: f"{begin}\n{table}\n{end}", text, count=1)


def replace_tables(text: str, tables: Mapping[str, str]) -> str:
    """``text`` with each node's table between its markers.

    Args:
        text: a markdown document.
        tables: node -> its table.

    Returns:
        The new text; a node whose markers are missing is a ValueError naming it.
    """
    for node, table in tables.items():
        try:
            text = replace_between(text, begin_marker(node), end_marker(node), table)
        except ValueError as error:
            raise ValueError(f"{error} for {node}") from None
    return text
