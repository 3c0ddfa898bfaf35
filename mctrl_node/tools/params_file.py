"""The node's parameters in a parameter file: read as the node reads them, and written
back as a person keeps the file.

Reading: a ROS 1 file (config/mctrl.yaml: the private parameters at the top) or a ROS 2
one (config/mctrl.ros2.yaml: node sections over ``ros__parameters``, matched to the
node's fully qualified name by rcl's rules: ``common.parameters``), and ``NAME:=VALUE``
words read as ``rosparam`` and ``_NAME:=VALUE`` read their values.

Writing (``--write``): ruamel.yaml's round-trip parser says where each value of the
node's section stands (line and column); only those values' text changes, each marked,
and every other byte stays, comments and other robots' sections included. (ruamel's own
dump would re-indent a file whose levels are indented differently, and move comments.)
The new text is written beside the file and renamed over it, once the node's reader
gives the measured values from it.
"""
from __future__ import annotations

import os
import tempfile
import time
from typing import Any, Dict, Iterator, List, NamedTuple, Optional, Tuple

from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError, YAMLError

from ..common.parameters import (
    ANY_NODE,
    NODE_NAME,
    PARAMS_KEY,
    assignment,
    file_parameters,
    yaml_value,
)
from ..core.settings import UsageError, unknown
from .atomic import write_beside

DEFAULT_NODE = "/" + NODE_NAME
#: How a value the tools wrote is marked; an old mark of ours is replaced, not kept.
MARK = "measured by mctrl-tool"
#: The indentation of a level where the file shows none to copy.
INDENT = 2


class ParamsError(Exception):
    """A parameter file or override that cannot be used: one line for the user."""


def read_params(path: str, node: str = DEFAULT_NODE) -> Dict[str, Any]:
    """Node ``node``'s parameters in ``path``; unknown names are an error (a typo)."""
    try:
        params = file_parameters(path, fully_qualified(node))
    except UsageError as err:
        raise ParamsError(str(err)) from err
    bad = unknown(params)
    if bad:
        raise ParamsError("{}: unknown parameter {} (a typo?)".format(path, ", ".join(bad)))
    return params


def overrides(words: List[str]) -> Dict[str, Any]:
    """``NAME:=VALUE`` (or ``_NAME:=VALUE``) words as parameters, values read as YAML."""
    out: Dict[str, Any] = {}
    for word in words:
        got = assignment(word)
        if got is None:
            raise ParamsError("expected NAME:=VALUE, got {!r}".format(word))
        name = got[0].lstrip("_~")
        if unknown({name: None}):
            raise ParamsError("unknown parameter {!r} (a typo?)".format(name))
        out[name] = yaml_value(got[1])
    return out


def fully_qualified(node: str) -> str:
    return node if node.startswith("/") else "/" + node


def show(value: Any) -> str:
    """A value as YAML writes it (true, 0.5, [49]); a float keeps its point (16.0,
    1.0e-05), as rcl needs for a double and PyYAML for a float."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        text = "{:.6g}".format(value)
        mantissa, e, exponent = text.partition("e")
        if "." not in mantissa and mantissa.lstrip("-").isdigit():
            mantissa += ".0"
        return mantissa + e + exponent
    if isinstance(value, (list, tuple)):
        return "[{}]".format(", ".join(show(v) for v in value))
    return str(value)


class Section(NamedTuple):
    """One node section of a ROS 2 file: its name as written, the line of its
    ``ros__parameters`` key (0-based) and column, and the parameters (None if empty)."""

    name: str
    line: int
    column: int
    params: Optional[CommentedMap]


def parse(text: str, path: str) -> Any:
    """``text`` as ruamel's round-trip tree; ParamsError naming the line and column."""
    try:
        return YAML(typ="rt").load(text)
    except MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        where = path if mark is None else "{}:{}:{}".format(path, mark.line + 1,
                                                             mark.column + 1)
        raise ParamsError("{}: not a parameter file: {} (fix the file; it was not "
                          "changed)".format(where, err.problem or err.context)) from err
    except YAMLError as err:
        raise ParamsError("{}: not a parameter file: {}".format(path, err)) from err


def sections(tree: Any, prefix: str = "") -> Iterator[Section]:
    """The node sections of a ROS 2 file's tree, in the file's order."""
    if not isinstance(tree, CommentedMap):
        return
    for key in tree:
        value = tree[key]
        if str(key) == PARAMS_KEY and prefix and (value is None or
                                                  isinstance(value, CommentedMap)):
            line, column = tree.lc.key(key)
            yield Section(prefix, line, column, value)
        elif isinstance(value, CommentedMap):
            yield from sections(value, prefix + "/" + str(key) if prefix else str(key))


def last_line(node: Any, line: int) -> int:
    """The last line (0-based) any key or item below ``node`` stands on, at least
    ``line``."""
    if isinstance(node, CommentedMap):
        for key in node:
            line = max(line, node.lc.key(key)[0], node.lc.value(key)[0])
            line = last_line(node[key], line)
    elif isinstance(node, CommentedSeq):
        for i, item in enumerate(node):
            line = max(line, node.lc.item(i)[0])
            line = last_line(item, line)
    return line


class ParamsFile:
    """A parameter file of either generation as text, with the measured values set in
    one node's section; ``text`` is the file as it will be written."""

    def __init__(self, text: str, path: str, ros2: bool = False,
                 source: Optional[str] = None) -> None:
        self.path = path
        self._load(text, ros2, source or path)

    def _load(self, text: str, ros2: bool, source: str) -> None:
        """``text`` parsed; a file of no node section yet is ``ros2`` when it holds no
        parameter either (a new one), else rosparam's."""
        tree = parse(text, source)
        if tree is not None and not isinstance(tree, CommentedMap):
            raise ParamsError("{}: holds no node's parameters (a YAML mapping)".format(
                source))
        self.text = text
        self.tree: Optional[CommentedMap] = tree
        self.sections = list(sections(tree))
        self.ros2 = bool(self.sections) or (ros2 and not tree)

    @classmethod
    def read(cls, path: str, template: Optional[str] = None) -> "ParamsFile":
        """``path``, or when it does not exist ``template``'s text, or a new file of the
        generation ROS_VERSION names."""
        source = path if os.path.exists(path) else template
        if source is None:
            ros2 = os.environ.get("ROS_VERSION") == "2"
            return cls(new_file(ros2), path, ros2)
        try:
            with open(source, encoding="utf-8") as f:
                return cls(f.read(), path, source=source)
        except OSError as err:
            raise ParamsError("cannot read {}: {}".format(source, err.strerror or err)) \
                from err

    def section_for(self, node: str) -> Optional[Section]:
        """Where ``node``'s values go in a ROS 2 file: its own section (the last, as
        the last wins), else ``/**`` when the file has no other; None: a new one."""
        fqn = fully_qualified(node)
        own = [s for s in self.sections if fully_qualified(s.name) == fqn]
        if own:
            return own[-1]
        if self.sections and all(s.name == ANY_NODE for s in self.sections):
            return self.sections[-1]
        return None

    def where(self, node: str) -> str:
        """The section the values go to, as a person reads it."""
        if not self.ros2:
            return "the top level"
        section = self.section_for(node)
        return "section {}".format(section.name if section else fully_qualified(node) +
                                   " (new)")

    def set(self, node: str, params: Dict[str, Any], tool: str) -> None:
        """``params`` set in ``node``'s section, each value marked; the rest unchanged."""
        mark = "{} {} {}".format(MARK, tool, time.strftime("%Y-%m-%d"))
        lines = self.text.splitlines(keepends=True)
        if lines and not lines[-1].endswith("\n"):
            lines[-1] += "\n"
        if self.ros2:
            section = self.section_for(node)
            if section is None:
                lines += new_section(fully_qualified(node), self._indent(), params, mark)
                self._replace("".join(lines))
                return
            mapping, indent, after = self._room(section)
        else:
            mapping = self.tree
            indent = 0
            after = len(lines) - 1
        edits: Dict[int, List[str]] = {}
        added: List[str] = []
        for name, value in params.items():
            if mapping is not None and name in mapping:
                edits.update(replaced(mapping, name, value, mark, lines, self.path))
            else:
                added.append("{}{}: {}  # {}\n".format(" " * indent, name, show(value), mark))
        out: List[str] = []
        if after < 0:
            out += added
        for i, line in enumerate(lines):
            out += edits.get(i, [line])
            if i == after:
                out += added
        self._replace("".join(out))

    def _indent(self) -> int:
        """The file's step of indentation: a section's keys under its
        ``ros__parameters``."""
        for section in self.sections:
            if section.params:
                return section.params.lc.key(next(iter(section.params)))[1] - section.column
        return INDENT

    def _room(self, section: Section) -> Tuple[Optional[CommentedMap], int, int]:
        """The section's parameters, the column of their keys, and the line after which
        a new one goes."""
        params = section.params
        if params is None or not len(params):
            if params is not None:
                raise ParamsError("{}: section {} is written on one line ({{}}); write its "
                                  "ros__parameters as a block".format(self.path, section.name))
            return None, section.column + self._indent(), section.line
        first = next(iter(params))
        return params, params.lc.key(first)[1], last_line(params, section.line)

    def _replace(self, text: str) -> None:
        self._load(text, self.ros2, self.path)

    def check(self, node: str, params: Dict[str, Any]) -> None:
        """The node, reading the file as it will be, gets ``params``: a later section of
        the same name would win over the one written."""
        got = self._as_node_reads(node)
        for name, value in params.items():
            want = yaml_value(show(value))
            if got.get(name) != want:
                raise ParamsError("{}: the node would read {} = {} from this file, not the "
                                  "measured {} (a later section sets it: edit it by hand)"
                                  .format(self.path, name, show(got.get(name)), show(value)))

    def _as_node_reads(self, node: str) -> Dict[str, Any]:
        folder = os.path.dirname(os.path.abspath(self.path))
        fd, tmp = tempfile.mkstemp(prefix=".mctrl-check-", suffix=".yaml", dir=folder)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(self.text)
            return file_parameters(tmp, fully_qualified(node))
        except UsageError as err:
            raise ParamsError(str(err)) from err
        finally:
            os.unlink(tmp)

    def save(self) -> None:
        """The text written beside the file and renamed over it (the old one whole until
        then), with the old file's permissions."""
        write_beside(self.path, self.text)

    def notes(self, node: str) -> Dict[str, str]:
        """The comment on each of ``node``'s parameters' lines (``gear_ratio: 16.0  # the
        sticker``), as the file says them, for the report beside each setting."""
        mappings = [self.tree] if not self.ros2 else [
            s.params for s in self.sections
            if s.params is not None and (s.name == ANY_NODE or
                                         fully_qualified(s.name) == fully_qualified(node))]
        out: Dict[str, str] = {}
        for mapping in (m for m in mappings if m is not None):
            for key in mapping:
                token = (mapping.ca.items.get(key) or [None] * 3)[2]
                text = token.value.split("\n", 1)[0].lstrip("#").strip() if token else ""
                if text and str(key) != PARAMS_KEY:
                    out[str(key)] = text
        return out


def replaced(mapping: CommentedMap, name: str, value: Any, mark: str, lines: List[str],
             path: str) -> Dict[int, List[str]]:
    """The lines that change when ``name`` in ``mapping`` becomes ``value``: its own
    line with the new value and mark, and a block list's item lines gone."""
    key_line, _ = mapping.lc.key(name)
    value_line, column = mapping.lc.value(name)
    old = mapping[name]
    edits: Dict[int, List[str]] = {}
    if value_line != key_line:
        if not isinstance(old, CommentedSeq):
            raise ParamsError("{}:{}: {} spans lines; write it on one line, then run again"
                              .format(path, key_line + 1, name))
        for i in range(len(old)):
            edits[old.lc.item(i)[0]] = []
        line = lines[key_line]
        column = line.index(":", mapping.lc.key(name)[1] + len(str(name))) + 1
        end = len(line.rstrip("\r\n"))
        rest = line[column:end]
        comment = rest.strip()[1:].strip() if rest.strip().startswith("#") else ""
        head = line[:column] + " "
    else:
        line = lines[key_line]
        end, comment = value_end(line, column, path, key_line)
        head = line[:column]
    was = line[column:end].strip() if value_line == key_line else show(list(old))
    own = user_comment(comment)
    newline = line[len(line.rstrip("\r\n")):] or "\n"
    edits[key_line] = ["{}{}  # {} (was {}){}{}".format(
        head, show(value), mark, was, "; " + own if own else "", newline)]
    return edits


def user_comment(comment: str) -> str:
    """What a person wrote in a value's comment, without a mark of ours before it."""
    if not comment.startswith(MARK):
        return comment
    cut = comment.find("); ")
    return comment[cut + 3:] if cut >= 0 else ""


def value_end(line: str, column: int, path: str, index: int) -> Tuple[int, str]:
    """Where the one-line value starting at ``column`` ends, and the comment after it."""
    text = line.rstrip("\r\n")
    if text[column:column + 1] in ("'", '"'):
        end = text.find(text[column], column + 1) + 1
    elif text[column:column + 1] == "[":
        end = text.find("]", column) + 1
    else:
        cut = text.find(" #", column)
        end = len(text[:cut].rstrip()) if cut >= 0 else len(text.rstrip())
    if end <= column:
        raise ParamsError("{}:{}: a value spans lines; write it on one line, then run again"
                          .format(path, index + 1))
    rest = text[end:].strip()
    return end, rest[1:].strip() if rest.startswith("#") else ""


def new_section(fqn: str, indent: int, params: Dict[str, Any], mark: str) -> List[str]:
    """A ROS 2 node section holding ``params``, at the end of a file."""
    pad = " " * indent
    return ["{}:\n".format(fqn), "{}{}:\n".format(pad, PARAMS_KEY)] + [
        "{}{}: {}  # {}\n".format(pad * 2, name, show(value), mark)
        for name, value in params.items()]


def new_file(ros2: bool) -> str:
    """A parameter file holding nothing yet, of the generation asked."""
    if ros2:
        return "# MCtrlNode parameters measured on this robot\n/**:\n  ros__parameters:\n"
    return "# MCtrlNode parameters measured on this robot\n"
