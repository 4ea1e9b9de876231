"""The real recogniser, loaded once per session (about a second)."""
import pytest

from avar_ros.core.activities import load_activities
from avar_ros.core.speech.recogniser import build_prompt, WhisperRecogniser


@pytest.fixture(scope='session')
def recogniser():
    return WhisperRecogniser(prompt=build_prompt((a.verb, a.synonyms) for a in load_activities()))
