"""MkDocs hook: keep the strict build strict about links, not about units in brackets.

Docstrings write units in square brackets ("the eigenvalues as [Re, Im] [1/s]"), which Markdown reads as a
reference link ``[Re, Im][1/s]`` and mkdocs-autorefs then reports as a missing cross-reference.  This hook
drops that warning when the "target" cannot be a Python identifier (it holds a slash, a space, a digit
first, ...); a missing cross-reference to a dotted name still fails the build.
"""
from __future__ import annotations

import logging
import re

_MISSING = re.compile(r"Could not find cross-reference target '([^']*)'")
_IDENTIFIER = re.compile(r"^[A-Za-z_][\w.]*$")


class _UnitsInBrackets(logging.Filter):
    def filter(self, record: logging.LogRecord) -> bool:
        m = _MISSING.search(record.getMessage())
        return not (m and not _IDENTIFIER.match(m.group(1)))


def on_config(config):
    # the strict build counts warnings with a handler on the "mkdocs" logger, added before on_config
    for handler in logging.getLogger("mkdocs").handlers:
        if not any(isinstance(f, _UnitsInBrackets) for f in handler.filters):
            handler.addFilter(_UnitsInBrackets())
    return config
