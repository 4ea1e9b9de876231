"""The real offline fastText model (scripts/setup.sh builds it at $AVAR_FASTTEXT_MODEL)."""
import os
from pathlib import Path

import pytest

from avar_ros.core.audio.vectors import FastTextVectors


@pytest.fixture(scope='session')
def vectors():
    path = Path(os.environ.get('AVAR_FASTTEXT_MODEL', ''))
    assert path.is_file(), f'fastText model {path} missing: run scripts/setup.sh first'
    return FastTextVectors(path)
