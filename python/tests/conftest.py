import os
import pathlib
import shutil

import pytest


@pytest.fixture
def cli():
    """Path of the facet CLI built next to the package (set by ctest), or on the PATH."""
    path = os.environ.get("FACET_CLI") or shutil.which("facet")
    if not path:
        pytest.skip("the facet CLI is not built (FACET_CLI unset and no facet on the PATH)")
    return path


@pytest.fixture
def data_dir():
    value = os.environ.get("FACET_DATA_DIR")  # unset: skipped (Path("") would be the cwd)
    path = pathlib.Path(value) if value else None
    if path is None or not path.is_dir():
        pytest.skip(f"shared data folder absent ({path}): acceptance-style checks skipped")
    return path
