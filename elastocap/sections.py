"""Options built from configuration sections, one pattern for all (no physics here).

Every options class (``dynamics.options.SolverOptions``, ``analysis.options.AnalysisOptions``, the studies'
``studies.options``) is a frozen dataclass beside what it configures, derived from ``SectionOptions``:

* ``from_section(section)``: the options of a configuration section (a mapping; None or missing keys take the
  defaults; options are returned as they are), values converted where the section's form differs (lists to
  tuples, nested sections to their options) by the class's ``_from_mapping``;
* a key the class has no field for is refused by ``known_keys``: ``ValueError`` with one message per key in
  the form ``config.check_config`` gives for a key the schema does not know (``unknown_key_message``);
* ``updated(**changes)``: a copy with the given fields replaced, values as the fields hold them
  (``dataclasses.replace``), an unknown name refused as above;
* ``as_dict()``: the options as the section would give them; ``names()``: the field names.
"""

from __future__ import annotations

import difflib
from dataclasses import asdict, fields, replace
from typing import ClassVar


def closest(key, known) -> str | None:
    """The known key closest to ``key`` (difflib), or None if none is close."""
    close = difflib.get_close_matches(str(key), sorted(map(str, known)), n=1)
    return close[0] if close else None


def unknown_key_message(dotted: str, close: str | None) -> str:
    """``"<dotted>: unknown key"``, with ``(did you mean '<close>'?)`` where a known key is close."""
    return f"{dotted}: unknown key" + (f" (did you mean {close!r}?)" if close else "")


def known_keys(section, known, where: str) -> dict:
    """``section`` (a mapping or None) as a new dict, refused with ``ValueError`` where it has a key outside
    ``known``: one ``unknown_key_message`` per such key (``where`` is the section's dotted path), then the known
    keys."""
    section = dict(section or {})
    known = sorted(map(str, known))
    unknown = sorted(set(map(str, section)) - set(known))
    if unknown:
        messages = "; ".join(unknown_key_message(f"{where}.{k}", closest(k, known)) for k in unknown)
        raise ValueError(f"{messages} (known: {', '.join(known)})")
    return section


class SectionOptions:
    """The pattern of every options class (module docstring); a subclass is a frozen dataclass and sets
    ``SECTION``, the dotted path of its configuration section."""

    SECTION: ClassVar[str] = ""

    @classmethod
    def names(cls) -> list[str]:
        return [f.name for f in fields(cls)]

    @classmethod
    def from_section(cls, section=None, where: str | None = None):
        """The options of a configuration section (module docstring); ``where`` names it in messages (default
        ``SECTION``)."""
        if isinstance(section, cls):
            return section
        where = cls.SECTION if where is None else where
        return cls(**cls._from_mapping(known_keys(section, cls.names(), where), where))

    @classmethod
    def _from_mapping(cls, section: dict, where: str) -> dict:
        """The constructor's arguments from a section's known keys (as they are, unless a class converts)."""
        return section

    def updated(self, **changes):
        """A copy with the given fields replaced (values as the fields hold them)."""
        known_keys(changes, self.names(), self.SECTION)
        return replace(self, **changes)

    def as_dict(self) -> dict:
        return asdict(self)


__all__ = ["SectionOptions", "closest", "known_keys", "unknown_key_message"]
