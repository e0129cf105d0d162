"""``python -m mrrt``: the same as the ``mrrt`` command."""

from .cli import console

console()
