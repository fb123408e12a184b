"""YAML read without the two ways a few hundred bytes exhaust a machine: aliases (a "billion
laughs" file of 371 bytes expands past gigabytes once its values are walked) and deep nesting
(Python's recursion limit, hit as a RecursionError that names no file). The files this stack
reads (motor files, ROS 2 parameter files) have no use for either; rcl's own parameter parser
refuses aliases too ("Will not support aliasing"), so a params file with one would not start a
node anyway. Pure Python and PyYAML."""

from __future__ import annotations

import yaml

from jump_design_pkg.errors import Refused

# Deeper than any parameter or motor file nests (a params file is 3 levels: node,
# ros__parameters, value), far below Python's recursion limit.
MAX_DEPTH = 32  # [levels]


class _PlainLoader(yaml.SafeLoader):
    """safe_load refusing an alias at the first one and nesting beyond MAX_DEPTH."""

    def __init__(self, stream) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.YAMLError(f"aliases are not allowed (line {event.start_mark.line + 1})")
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                event = self.peek_event()
                raise yaml.YAMLError(f"nested deeper than {MAX_DEPTH} levels "
                                     f"(line {event.start_mark.line + 1})")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def load_plain_yaml(text: str, where: str, what: str):
    """The document `text` holds; Refused(where, "not <what>: reason") when it is not YAML, has
    an alias or nests too deep."""
    try:
        return yaml.load(text, Loader=_PlainLoader)  # noqa: S506 - a SafeLoader subclass
    except (yaml.YAMLError, RecursionError) as error:
        reason = "nested too deeply" if isinstance(error, RecursionError) else str(error)
        raise Refused(where, f"not {what}: {reason}") from None
