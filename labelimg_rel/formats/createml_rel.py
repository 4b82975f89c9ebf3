"""The reference format's module under its older name: code written against it keeps working.

New code imports ``labelimg_rel.formats.reference``; these are the same functions.
"""

from .reference import (
    RESOLVED_PREFIX,
    entry_index,
    is_resolved_flag,
)
from .reference import parse_reference as parse_createml_rel
from .reference import parse_reference_single as parse_createml_rel_single
from .reference import read_reference as read_createml_rel
from .reference import read_reference_single as read_createml_rel_single
from .reference import to_reference as to_createml_rel
from .reference import write_reference as write_createml_rel

__all__ = ["RESOLVED_PREFIX", "entry_index", "is_resolved_flag", "parse_createml_rel",
           "parse_createml_rel_single", "read_createml_rel", "read_createml_rel_single",
           "to_createml_rel", "write_createml_rel"]
