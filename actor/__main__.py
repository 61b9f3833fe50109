"""`python -m actor` is the `rae` command."""
from .cli import main

main()
