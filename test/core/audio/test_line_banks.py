"""The hand-written line banks of unlisted verbs, tools and objects."""
from avar_ros.core.activities import load_activities
from avar_ros.core.audio.line_banks import DEV, DEV_NEUTRAL, FRESH, FRESH_NEUTRAL

LABELS = [a.label for a in load_activities()]


def test_every_class_has_its_lines_in_both_banks():
    for bank in (FRESH, DEV):
        assert {label for _, label in bank} == set(LABELS)
        assert min(sum(label == k for _, label in bank) for k in LABELS) >= 8


def test_the_banks_share_no_line_and_repeat_none():
    lines = [t for t, _ in FRESH] + [t for t, _ in DEV] + list(FRESH_NEUTRAL) + list(DEV_NEUTRAL)
    assert len(lines) == len(set(lines)) == 70 + 56 + 20 + 12
