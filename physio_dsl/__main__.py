"""``python -m physio_dsl``: the same as the ``physio`` command."""

from .cli import entry

entry()
