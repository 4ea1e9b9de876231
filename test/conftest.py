"""Shared fixtures: a ROS domain of its own for every test that talks DDS."""
import itertools
import os

import pytest

_domains = itertools.count()


@pytest.fixture
def domain_id() -> int:
    """Return a ROS_DOMAIN_ID (1..100) unique within this run and unlikely to clash with others."""
    return 1 + (os.getpid() * 13 + next(_domains)) % 100
