"""``python -m build_tables``: build the chart database (placeholder until the table build lands)."""

from __future__ import annotations

import sys


def main(argv: list[str] | None = None) -> int:
    """Entry point; the table build is not implemented yet."""
    print("build_tables: the table build is not implemented yet", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
