"""Hand-written lines that name an activity by words no class list holds (synthetic, not speech).

Two banks beside the generated ones of `avar_ros.core.data.spoken_lines.unlisted_set`:

- `FRESH`: written in one go before the rules of this change were tuned, and never looked at
  line by line afterwards (only its totals are read): the check that a gain on the tune lines
  holds. Its verbs, tools and objects are others than those of the generated 'tune' and 'report'
  banks, but for a few compounds that share a head with them (speed peeler, paper towel).
- `DEV`: written afterwards to tune on, beside the generated 'tune' bank, with other words again
  (but for a few heads: potato peeler, pizza dough).

Each activity line names its activity by a manner or near-synonym verb, a tool, or only the thing
worked on; `*_NEUTRAL` lines name tools and objects in talk that names no activity. Labels are
those of config/activities.yaml.
"""

FRESH = (
    # sweep
    ("I'm pushing the sweeper across the floor", 'sweep'),
    ('let me get rid of the debris on the floor', 'sweep'),
    ("I'll gather up the dirt from the floor", 'sweep'),
    ('okay, the litter on the kitchen floor', 'sweep'),
    ("I'm busy with the carpet sweeper", 'sweep'),
    ('time for the dust bunnies under the table', 'sweep'),
    ('let me clear the sand off the floor', 'sweep'),
    ('using the push broom on the patio', 'sweep'),
    ('the sawdust on the floor next', 'sweep'),
    ('now the hearth brush and the dust pan', 'sweep'),
    # wipe
    ("I'm blotting the coffee off the table", 'wipe'),
    ('let me buff the worktop', 'wipe'),
    ("I'll sanitize the counter now", 'wipe'),
    ('disinfecting the table top', 'wipe'),
    ('using the paper towel on the counter', 'wipe'),
    ('time for the scouring pad', 'wipe'),
    ('okay, the grease on the stove top', 'wipe'),
    ('let me handle the sticky spots on the table', 'wipe'),
    ('now the fingerprints on the fridge door', 'wipe'),
    ('I will squeegee the glass shelf', 'wipe'),
    # cut
    ("I'll quarter the tomatoes", 'cut'),
    ('let me snip the chives', 'cut'),
    ("I'm sawing through the loaf", 'cut'),
    ('fillet the fish please', 'cut'),
    ('split the rolls in two', 'cut'),
    ('time for the bread knife', 'cut'),
    ('using the kitchen scissors on the herbs', 'cut'),
    ("I'm working with the mandoline", 'cut'),
    ('sliver the almonds', 'cut'),
    ('now the carving knife', 'cut'),
    # stir
    ("I'm muddling the mint in the glass", 'stir'),
    ('paddle the porridge so it does not stick', 'stir'),
    ('using the spatula in the pot', 'stir'),
    ("I'm busy with the swizzle stick", 'stir'),
    ('time for the stirring paddle', 'stir'),
    ('let me handle the custard on the stove', 'stir'),
    ('now the simmering gravy', 'stir'),
    ('I keep the spoon going round the saucepan', 'stir'),
    ("I'll poke the embers of the risotto around with a spoon", 'stir'),
    ('okay, the soup pot and the long spoon', 'stir'),
    # roll
    ("I'm smoothing out the fondant", 'roll'),
    ('let me even out the marzipan', 'roll'),
    ("I'll sheet the pasta dough", 'roll'),
    ('using the roller on the shortcrust', 'roll'),
    ('now the dough roller', 'roll'),
    ("I'm busy with the pastry roller", 'roll'),
    ('time for the fondant', 'roll'),
    ('let me press the marzipan flat', 'roll'),
    ('okay, the tortilla dough', 'roll'),
    ('I will thin the sheet of pasta', 'roll'),
    # mix
    ("I'm emulsifying the vinaigrette", 'mix'),
    ('mingle the flour and the sugar', 'mix'),
    ("I'll amalgamate the butter and the sugar", 'mix'),
    ('using the food processor on the ingredients', 'mix'),
    ('now the hand mixer', 'mix'),
    ("I'm busy with the egg beater", 'mix'),
    ('time for the dough hook', 'mix'),
    ('okay, the meringue', 'mix'),
    ('let me handle the pancake mixture', 'mix'),
    ('work the butter into the flour', 'mix'),
    # peel
    ("I'll shuck the corn now", 'peel'),
    ('let me take the skin off the potatoes', 'peel'),
    ("I'm removing the peel from the oranges", 'peel'),
    ('get the shells off the prawns', 'peel'),
    ('using the zester on the lemon', 'peel'),
    ("I'm busy with the speed peeler", 'peel'),
    ('okay, the eggshells', 'peel'),
    ('let me handle the husks of the corn', 'peel'),
    ('now the pith of the grapefruit', 'peel'),
    ('I will flay the fish', 'peel'),
)

FRESH_NEUTRAL = (
    'where did you put the mandoline', 'I bought a new spatula', 'the dough is in the fridge',
    'hand me the scouring pad', 'the sweeper needs new batteries', 'is the food processor clean',
    'the fondant is too expensive', 'my sister gave me this zester', 'where are the eggshells',
    'I like the smell of the vinaigrette', 'the carving knife is in the drawer',
    'we have no more paper towels', 'the corn is from the market', 'put the hand mixer back',
    'have you seen the dough hook', 'the gravy was lovely yesterday',
    'I am reading the recipe for the custard', 'the kettle is boiling',
    'call me when the oven is ready', 'the bread knife is blunt',
)

DEV = (
    # sweep
    ("I'm busy with the hand broom", 'sweep'),
    ('let me tidy up the floor', 'sweep'),
    ('time for the sweeping brush', 'sweep'),
    ('using the dust brush on the floorboards', 'sweep'),
    ('now the grit on the floor', 'sweep'),
    ('I will clear the leaves off the porch', 'sweep'),
    ('okay, the bits on the kitchen floor', 'sweep'),
    ('let me handle the dust on the floor', 'sweep'),
    # wipe
    ("I'm rinsing the worktop", 'wipe'),
    ('let me dry the table', 'wipe'),
    ('shine the counter please', 'wipe'),
    ('using the tea towel on the table', 'wipe'),
    ("I'm busy with the kitchen roll", 'wipe'),
    ('time for the duster', 'wipe'),
    ('okay, the smudges on the table', 'wipe'),
    ('let me handle the splashes on the counter', 'wipe'),
    # cut
    ("I'll hash the potatoes", 'cut'),
    ('cleave the ribs please', 'cut'),
    ("I'm segmenting the orange", 'cut'),
    ('let me portion the cake', 'cut'),
    ('using the chef knife on the celery', 'cut'),
    ("I'm busy with the serrated knife", 'cut'),
    ('time for the pizza cutter', 'cut'),
    ('okay, the baguette into pieces', 'cut'),
    # stir
    ("I'm swishing the tea around", 'stir'),
    ('let me twirl the spoon in the soup', 'stir'),
    ('using the soup spoon in the broth', 'stir'),
    ("I'm busy with the coffee stirrer", 'stir'),
    ('time for the wooden paddle', 'stir'),
    ('let me handle the caramel in the pan', 'stir'),
    ('now the curry on the stove', 'stir'),
    ('I am turning the jam with a spoon', 'stir'),
    # roll
    ('let me level the puff pastry', 'roll'),
    ("I'm thinning the pizza dough", 'roll'),
    ('pat out the biscuit dough', 'roll'),
    ('using the roller on the pasta', 'roll'),
    ("I'm busy with the pasta machine", 'roll'),
    ('time for the rolling board', 'roll'),
    ('okay, the cookie dough', 'roll'),
    ('I will press the pastry thin', 'roll'),
    # mix
    ("I'm mashing the potatoes", 'mix'),
    ('let me merge the wet and dry ingredients', 'mix'),
    ("I'll fluff the eggs", 'mix'),
    ('using the stand mixer on the cake mix', 'mix'),
    ("I'm busy with the balloon whisk", 'mix'),
    ('time for the immersion blender', 'mix'),
    ('okay, the salad dressing', 'mix'),
    ('let me handle the smoothie', 'mix'),
    # peel
    ("I'm scaling the fish", 'peel'),
    ('let me unwrap the garlic cloves', 'peel'),
    ('remove the skin from the onion', 'peel'),
    ('using the swivel peeler on the carrots', 'peel'),
    ("I'm busy with the potato peeler", 'peel'),
    ('time for the peeling knife', 'peel'),
    ('okay, the outer leaves of the cabbage', 'peel'),
    ('now the pods of the peas', 'peel'),
)

DEV_NEUTRAL = (
    'where did you put the hand broom', 'the pasta machine is broken', 'the duster is old',
    'I bought a stand mixer', 'the curry smells great', 'hand me the tea towel',
    'the pizza cutter is in the drawer', 'my potato peeler is new', 'the pastry is in the fridge',
    'is the smoothie cold', 'where are the peas', 'I love this balloon whisk',
)
