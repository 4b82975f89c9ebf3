"""Regenerate the canvas snapshot references, from the repository root:

    python -m tests.e2e.snapshots --update     rewrite every reference PNG (then look at them)
    python -m tests.e2e.snapshots              compare only (the same as the test file)

Other arguments go to pytest (e.g. ``-k carried``). The same as
``LABELIMG_REL_UPDATE_SNAPSHOTS=1 python -m pytest tests/e2e/test_canvas_snapshots.py``.
"""

from __future__ import annotations

import os
import sys

UPDATE_ENV = "LABELIMG_REL_UPDATE_SNAPSHOTS"


def main(argv: list[str]) -> int:
    import pytest

    if "--update" in argv:
        argv = [a for a in argv if a != "--update"]
        os.environ[UPDATE_ENV] = "1"
    here = os.path.dirname(os.path.abspath(__file__))
    return pytest.main(["-q", "-p", "no:cacheprovider",
                        os.path.join(here, "test_canvas_snapshots.py"), *argv])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
