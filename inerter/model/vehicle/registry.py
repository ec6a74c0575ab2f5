"""Name -> class registries for the lap-time submodels (tyre, aero, engine, ...).

Each submodel family has one :class:`Registry`; a class joins it with the
``@REGISTRY.register("name")`` decorator and is built from a config mapping with
``REGISTRY.build(node)``, which reads the ``model`` key.  An unknown name is an
:class:`~inerter.errors.InputError` listing the valid names (never an if/elif chain).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Generic, TypeVar

from inerter.config import ConfigNode
from inerter.errors import InputError

T = TypeVar("T")


class Registry(Generic[T]):
    """A dict of submodel classes of one family.

    Parameters
    ----------
    family : str
        Human name of the family, used in messages ("tyre", "aero").
    default : str, optional
        The model used when a config omits the ``model`` key.
    """

    def __init__(self, family: str, default: str | None = None) -> None:
        self.family = family
        self.default = default
        self._classes: dict[str, type] = {}

    def register(self, name: str) -> Callable[[type], type]:
        """Class decorator adding ``cls`` under ``name`` (sets ``cls.name``)."""

        def deco(cls: type) -> type:
            if name in self._classes:
                raise ValueError(f"{self.family} model {name!r} registered twice")
            cls.name = name
            self._classes[name] = cls
            return cls

        return deco

    def names(self) -> list[str]:
        """The registered names, sorted."""
        return sorted(self._classes)

    def get(self, name: str, *, file=None, field=None) -> type:
        """The class registered as ``name``; unknown names raise InputError."""
        try:
            return self._classes[name]
        except KeyError:
            raise InputError(
                f"unknown {self.family} model {name!r}",
                file=file,
                field=field,
                expected="one of " + ", ".join(self.names()),
            ) from None

    def build(self, node: ConfigNode, **context) -> T:
        """Build a submodel from ``node`` (its ``model`` key picks the class).

        The class's ``from_config(node, **context)`` reads its own keys; ``node.done()``
        is called afterwards so that unknown keys are errors.
        """
        name = node.string("model", self.default)
        if name is None:
            raise node.error("model", "missing required key", expected="one of " + ", ".join(self.names()))
        cls = self.get(name, file=node.file, field=node.key("model"))
        obj = cls.from_config(node, **context)
        node.done()
        return obj
