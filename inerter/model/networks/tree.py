"""The expression tree of a series-parallel mechanical network.

A network is a tree whose leaves are ideal elements (spring k [N/m], damper
c [N s/m], inerter b [kg]) and whose inner nodes are ``series`` and
``parallel`` combinations.  Nodes are immutable; the tree carries no numbers,
values are supplied per evaluation (``name -> float or array``).

Zero-valued elements (:func:`prune`): an element whose value is exactly 0 has
zero admittance.  In a parallel combination it is absent; in a series
combination it disconnects the whole series branch (no force can be
transmitted through it), which then is absent from its parent in turn.  A
network whose root is disconnected transmits no force at all (Y = 0).
"""

from __future__ import annotations

from dataclasses import dataclass

KINDS = ("spring", "damper", "inerter")
#: prefix letter of a bare parameter name -> element kind
PREFIX_KIND = {"k": "spring", "c": "damper", "b": "inerter"}


@dataclass(frozen=True)
class Element:
    """One ideal element: ``kind`` in :data:`KINDS`, value given by parameter ``name``."""

    kind: str
    name: str
    explicit: bool = False  # written as spring(x) etc. (kept for printing)

    def expression(self) -> str:
        if self.explicit or PREFIX_KIND.get(self.name[:1].lower()) != self.kind:
            return f"{self.kind}({self.name})"
        return self.name


@dataclass(frozen=True)
class Combo:
    """A ``series`` or ``parallel`` combination of at least one child node."""

    op: str
    children: tuple

    def expression(self) -> str:
        return f"{self.op}(" + ", ".join(c.expression() for c in self.children) + ")"


Node = Element | Combo


def elements(node: Node):
    """Yield the elements of ``node`` depth-first, left to right."""
    if isinstance(node, Element):
        yield node
    else:
        for child in node.children:
            yield from elements(child)


def contains_inerter(node: Node) -> bool:
    """True if any element below ``node`` is an inerter."""
    return any(e.kind == "inerter" for e in elements(node))


def _combine(op: str, children: list) -> Node | None:
    if not children:
        return None
    if len(children) == 1:
        return children[0]
    return Combo(op, tuple(children))


def prune(node: Node, zero: frozenset) -> Node | None:
    """The tree with the elements named in ``zero`` (value exactly 0) taken out.

    Parameters
    ----------
    node : Element or Combo
        The tree.
    zero : frozenset of str
        Names of the parameters whose value is 0.

    Returns
    -------
    Element, Combo or None
        The equivalent tree without zero-valued elements; ``None`` when the
        node transmits no force (zero admittance).  A zero element is absent
        from a parallel combination and disconnects a series one.
    """
    if isinstance(node, Element):
        return None if node.name in zero else node
    kids = [prune(c, zero) for c in node.children]
    if node.op == "series":
        if any(k is None for k in kids):
            return None
        return _combine("series", kids)
    return _combine("parallel", [k for k in kids if k is not None])


_REMOVED = None


def strip_inerters(node: Node) -> Node | None:
    """The conventional suspension: ``node`` with its inerter branches removed.

    Rules: an inerter directly in a parallel combination is dropped; a series
    branch of a parallel combination that contains an inerter anywhere (the
    inerter device with its top mount, friction...) is removed as a whole; an
    inerter directly in series (with the root or another series) disconnects
    that series.  Returns ``None`` when nothing is left.
    """
    if isinstance(node, Element):
        return _REMOVED if node.kind == "inerter" else node
    if node.op == "parallel":
        kept = []
        for child in node.children:
            if isinstance(child, Combo) and child.op == "series" and contains_inerter(child):
                continue
            stripped = strip_inerters(child)
            if stripped is not _REMOVED:
                kept.append(stripped)
        return _combine("parallel", kept)
    kids = [strip_inerters(c) for c in node.children]
    if any(k is _REMOVED for k in kids):
        return _REMOVED
    return _combine("series", kids)


def merge_like(node: Node) -> Node:
    """Flatten nested combinations of the same kind (``series(a, series(b, c))`` -> ``series(a, b, c)``)."""
    if isinstance(node, Element):
        return node
    kids = []
    for child in node.children:
        child = merge_like(child)
        if isinstance(child, Combo) and child.op == node.op:
            kids.extend(child.children)
        else:
            kids.append(child)
    return _combine(node.op, kids)
