"""The hand-written line banks of unlisted verbs, tools and objects."""
from avar_ros.core.activities import load_activities
from avar_ros.core.audio.line_banks import (DEV, DEV2, DEV2_NEUTRAL, DEV3_NEUTRAL, DEV_NEUTRAL,
                                            FRESH, FRESH_NEUTRAL, HOLD1, HOLD1_NEUTRAL, HOLD2,
                                            HOLD2_NEUTRAL, HOLD3, HOLD3_NEUTRAL, HOLD4,
                                            HOLD4_NEUTRAL, HOLD5, HOLD5_NEUTRAL, HOLD6,
                                            HOLD6_NEUTRAL, HOLD7, HOLD7_NEUTRAL, HOLD8,
                                            HOLD8_NEUTRAL, HOLD9, HOLD9_NEUTRAL, HOLD10,
                                            HOLD10_NEUTRAL, HOLD11, HOLD11_NEUTRAL, HOLD12,
                                            HOLD12_NEUTRAL, HOLD13, HOLD13_NEUTRAL, HOLD14,
                                            HOLD14_NEUTRAL, HOLD15, HOLD15_NEUTRAL, HOLD16,
                                            HOLD16_NEUTRAL, DEV4, DEV4_NEUTRAL, DEV5,
                                            DEV5_NEUTRAL, KITCHEN, KITCHEN_NEUTRAL)

LABELS = [a.label for a in load_activities()]
BANKS = {'FRESH': (FRESH, FRESH_NEUTRAL), 'DEV': (DEV, DEV_NEUTRAL),
         'KITCHEN': (KITCHEN, KITCHEN_NEUTRAL), 'DEV2': (DEV2, DEV2_NEUTRAL),
         'HOLD1': (HOLD1, HOLD1_NEUTRAL), 'HOLD2': (HOLD2, HOLD2_NEUTRAL),
         'HOLD3': (HOLD3, HOLD3_NEUTRAL), 'HOLD4': (HOLD4, HOLD4_NEUTRAL),
         'HOLD5': (HOLD5, HOLD5_NEUTRAL), 'HOLD6': (HOLD6, HOLD6_NEUTRAL),
         'HOLD7': (HOLD7, HOLD7_NEUTRAL), 'HOLD8': (HOLD8, HOLD8_NEUTRAL),
         'HOLD9': (HOLD9, HOLD9_NEUTRAL), 'HOLD10': (HOLD10, HOLD10_NEUTRAL),
         'HOLD11': (HOLD11, HOLD11_NEUTRAL), 'HOLD12': (HOLD12, HOLD12_NEUTRAL),
         'HOLD13': (HOLD13, HOLD13_NEUTRAL), 'HOLD14': (HOLD14, HOLD14_NEUTRAL),
         'DEV4': (DEV4, DEV4_NEUTRAL), 'DEV5': (DEV5, DEV5_NEUTRAL),
         'HOLD15': (HOLD15, HOLD15_NEUTRAL), 'HOLD16': (HOLD16, HOLD16_NEUTRAL),
         'DEV3': ((), DEV3_NEUTRAL)}


def test_every_class_has_its_lines_in_every_bank():
    for lines, _ in list(BANKS.values())[:-1]:  # DEV3 holds neutral lines only
        assert {label for _, label in lines} == set(LABELS)
        assert min(sum(label == k for _, label in lines) for k in LABELS) >= 8


def test_the_banks_share_no_line_and_repeat_none():
    lines = [t for bank, neutral in BANKS.values() for t in [t for t, _ in bank] + list(neutral)]
    # but neutral lines the helper writers of HOLD9 to HOLD16, DEV4 and DEV5 wrote alike
    repeated = {'What time is it?': 3, 'Play some music.': 2, 'Boil the kettle.': 2,
                'Pour me a glass of orange juice, would you?': 2,
                'Pour the milk into the jug.': 2, 'Set a timer for ten minutes.': 2,
                "Thanks, that's lovely.": 2}
    assert {t: lines.count(t) for t in set(lines) if lines.count(t) > 1} == repeated
    assert len(lines) == ((70 + 20) + (56 + 12) + (70 + 20) + (56 + 14) + 18 * (70 + 20) + 30)
