"""The one error of a refused input, for the design library, the sweeps and jumpctl alike.
Pure Python: jumpctl's lightest calls import it."""


class Refused(ValueError):
    """An input refused: the message names the field and says why (`field: reason`), and the
    two are apart as `field` and `reason`. jumpctl exits 2 on it; a node answers with it."""

    def __init__(self, field: str, reason: str) -> None:
        super().__init__(f"{field}: {reason}")
        self.field = field
        self.reason = reason

    @classmethod
    def of(cls, message: str) -> "Refused":
        """The refusal a peer's `field: reason` message carries (a node's answer)."""
        field, colon, reason = message.partition(": ")
        return cls(field, reason) if colon else cls("request", message)
