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
                                            HOLD16_NEUTRAL, HOLD17, HOLD17_NEUTRAL, HOLD18,
                                            HOLD18_NEUTRAL, DEV4, DEV4_NEUTRAL, DEV5,
                                            DEV5_NEUTRAL, DEV6, DEV6_NEUTRAL, DEV7, DEV7_NEUTRAL,
                                            DEV8_NEUTRAL, HOLD19_NEUTRAL, KITCHEN,
                                            KITCHEN_NEUTRAL)

LABELS = [a.label for a in load_activities()]
HELD_BACK = [f'HOLD{i}' for i in range(9, 20)]  # written by helpers that never saw the rules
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
         'DEV6': (DEV6, DEV6_NEUTRAL), 'DEV7': (DEV7, DEV7_NEUTRAL),
         'HOLD17': (HOLD17, HOLD17_NEUTRAL), 'HOLD18': (HOLD18, HOLD18_NEUTRAL),
         'DEV3': ((), DEV3_NEUTRAL), 'DEV8': ((), DEV8_NEUTRAL),
         'HOLD19': ((), HOLD19_NEUTRAL)}


def test_every_class_has_its_lines_in_every_bank():
    for lines, _ in [bank for bank in BANKS.values() if bank[0]]:  # not neutral-only banks
        assert {label for _, label in lines} == set(LABELS)
        assert min(sum(label == k for _, label in lines) for k in LABELS) >= 7


def _lines(names):
    return [t for name in names for bank, neutral in [BANKS[name]]
            for t in [t for t, _ in bank] + list(neutral)]


def test_no_line_is_both_tuned_on_and_held_back():
    held_back = _lines(HELD_BACK)
    tuned = _lines(name for name in BANKS if name not in HELD_BACK)
    assert not set(held_back) & set(tuned)
    assert len(tuned) == len(set(tuned))  # no tuning line twice
    assert len(tuned) == ((70 + 20) + (56 + 12) + (70 + 20) + (56 + 14) + 8 * (70 + 20) + 30
                          + (70 + 19) * 2 + (63 + 10) + (70 + 20) + 99)


def test_held_back_lines_repeat_only_as_the_helpers_wrote_them_alike():
    held_back = _lines(HELD_BACK)
    assert len(held_back) == 10 * (70 + 20) + 116
    # the helper writers of HOLD9 to HOLD19 wrote these alike (terse commands most of all)
    repeated = {'What time is it?': 4, 'Boil the kettle.': 3, 'Keep the soup moving.': 2,
                'Load the dishwasher.': 2, 'Bring the dressing together.': 2,
                'Broom the kitchen floor.': 2, 'Fry the eggs, sunny side.': 2,
                'Get the crumbs off the floor.': 2, 'Play some music.': 2,
                'Pour the milk into the jug.': 2, 'Rind off the oranges.': 2,
                'Set a timer for ten minutes.': 2, 'Soak up that spill.': 2,
                'Sponge down the worktop.': 2,
                'Taste the soup and tell me if it needs more salt.': 2}
    assert {t: held_back.count(t) for t in set(held_back) if held_back.count(t) > 1} == repeated
