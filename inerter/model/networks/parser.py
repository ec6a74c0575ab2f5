"""A small recursive-descent parser for network expressions (no ``eval``).

Grammar::

    node    := combo | wrapper | NAME
    combo   := ("series" | "parallel") "(" node ("," node)* ")"
    wrapper := ("spring" | "damper" | "inerter") "(" NAME ")"
    NAME    := [A-Za-z_][A-Za-z0-9_]*

A bare NAME's first letter gives its kind: ``k...`` spring [N/m], ``c...``
damper [N s/m], ``b...`` inerter [kg] (case-insensitive).  Any other name
needs a wrapper.  One name always denotes one value, so it may appear several
times but always as the same kind.  Errors raise :class:`InputError` giving
the column and what was expected there.
"""

from __future__ import annotations

import re

from inerter.errors import InputError
from inerter.model.networks.tree import KINDS, PREFIX_KIND, Combo, Element, Node

_TOKEN = re.compile(r"\s*(?:([A-Za-z_][A-Za-z0-9_]*)|(\()|(\))|(,)|(\S))")
_OPS = ("series", "parallel")


class _Parser:
    def __init__(self, text: str, file, field) -> None:
        self.text = text
        self.file = file
        self.field = field
        self.tokens = []  # (kind, value, column)
        pos = 0
        while True:
            m = _TOKEN.match(text, pos)
            if m is None:  # only trailing whitespace left
                break
            col = m.start() + len(m.group(0)) - len(m.group(0).lstrip())
            if m.group(1):
                self.tokens.append(("name", m.group(1), col))
            elif m.group(2):
                self.tokens.append(("(", "(", col))
            elif m.group(3):
                self.tokens.append((")", ")", col))
            elif m.group(4):
                self.tokens.append((",", ",", col))
            else:
                self.fail(col, f"unexpected character {m.group(5)!r}",
                          "a name, '(', ')' or ','")
            pos = m.end()
        self.tokens.append(("end", "", len(text)))
        self.i = 0
        self.kinds: dict[str, str] = {}

    def fail(self, col: int, message: str, expected: str):
        raise InputError(f"bad network expression {self.text!r} at column {col + 1}: {message}",
                         file=self.file, field=self.field, expected=expected)

    def peek(self):
        return self.tokens[self.i]

    def take(self, kind: str, expected: str):
        tok = self.tokens[self.i]
        if tok[0] != kind:
            what = "end of expression" if tok[0] == "end" else repr(tok[1])
            self.fail(tok[2], f"found {what}", expected)
        self.i += 1
        return tok

    def element(self, kind: str, name: str, col: int, explicit: bool) -> Element:
        previous = self.kinds.setdefault(name, kind)
        if previous != kind:
            self.fail(col, f"parameter {name!r} used as a {kind} but earlier as a {previous}",
                      "one kind per parameter name")
        return Element(kind, name, explicit)

    def node(self) -> Node:
        kind, value, col = self.take("name", "a parameter name, series(...), parallel(...), "
                                             "spring(...), damper(...) or inerter(...)")
        if self.peek()[0] == "(":
            self.i += 1
            if value in _OPS:
                children = [self.node()]
                while self.peek()[0] == ",":
                    self.i += 1
                    children.append(self.node())
                self.take(")", f"',' or ')' closing {value}(")
                return Combo(value, tuple(children))
            if value in KINDS:
                _, name, ncol = self.take("name", f"a parameter name inside {value}(...)")
                self.take(")", f"')' closing {value}(")
                return self.element(value, name, ncol, True)
            self.fail(col, f"unknown function {value!r}", "series, parallel, spring, damper or inerter")
        if value in _OPS or value in KINDS:
            self.fail(col, f"{value!r} needs '(' and arguments", f"{value}(...)")
        kind = PREFIX_KIND.get(value[0].lower())
        if kind is None:
            self.fail(col, f"cannot tell the kind of parameter {value!r}",
                      "a name starting with k (spring), c (damper) or b (inerter), "
                      "or spring(name)/damper(name)/inerter(name)")
        return self.element(kind, value, col, False)

    def parse(self) -> Node:
        if self.peek()[0] == "end":
            self.fail(0, "empty expression", "a network expression such as parallel(k_s, c_s)")
        root = self.node()
        self.take("end", "end of expression")
        return root


def parse_tree(text: str, *, file=None, field=None) -> Node:
    """Parse ``text`` into an expression tree (see the module docstring for the grammar).

    Parameters
    ----------
    text : str
        The expression, e.g. ``"series(k_i, parallel(k_s, c_s, b_s))"``.
    file, field : str, optional
        Where the expression came from, used in error messages.

    Raises
    ------
    InputError
        Naming the column of the first error and what was expected there.
    """
    if not isinstance(text, str):
        raise InputError(f"got {type(text).__name__} {text!r}", file=file, field=field,
                         expected="a network expression string")
    return _Parser(text, file, field).parse()
