"""Hand-written lines that name an activity by words no class list holds (synthetic, not speech).

Two banks beside the generated ones of `avar_ros.core.data.spoken_lines.unlisted_set`:

- `FRESH`: written in one go before the rules of this change were tuned, and never looked at
  line by line afterwards (only its totals are read): the check that a gain on the tune lines
  holds. Its verbs, tools and objects are others than those of the generated 'tune' and 'report'
  banks, but for a few compounds that share a head with them (speed peeler, paper towel).
- `DEV`: written afterwards to tune on, beside the generated 'tune' bank, with other words again
  (but for a few heads: potato peeler, pizza dough).
- `KITCHEN`: written in one go in the second round (issue 11), before any of its lines or of
  `DEV2` was measured, in the way people talk while they cook ("there's rice all over the floor,
  let me deal with it", "giving the risotto a swirl"), and committed before the first
  measurement: reported, never tuned on, read only as totals.
- `DEV2`: written with `KITCHEN`, right after it, to tune on in the second round; its manner
  verbs are others than those of `KITCHEN` (common tools and objects, broom, knife, spoon, pin,
  dough, recur).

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

KITCHEN = (
    # sweep
    ("I'm getting all the crumbs off the floor", 'sweep'),
    ('just doing the floor with the broom', 'sweep'),
    ("there's rice all over the floor, let me deal with it", 'sweep'),
    ("I'll get the dustpan out for this mess", 'sweep'),
    ('pushing the broom around the kitchen', 'sweep'),
    ('collecting the dust into the pan', 'sweep'),
    ("let me tidy the floor, it's covered in flour", 'sweep'),
    ("the floor's a state, broom time", 'sweep'),
    ('getting the bits out from under the cupboards', 'sweep'),
    ('scooping the crumbs into the dustpan', 'sweep'),
    # wipe
    ('giving the counter a quick once-over with a cloth', 'wipe'),
    ('mopping up the milk I spilled', 'wipe'),
    ('let me dab the table dry', 'wipe'),
    ("I'm sponging down the worktop", 'wipe'),
    ('getting the sauce off the hob with a cloth', 'wipe'),
    ('just drying the bench with a tea towel', 'wipe'),
    ('rubbing the stains off the table', 'wipe'),
    ("the table's sticky, I'll get a damp cloth on it", 'wipe'),
    ('degreasing the stove top', 'wipe'),
    ('let me get the spill up with some kitchen paper', 'wipe'),
    # cut
    ("I'm cubing the potatoes", 'cut'),
    ('mincing the garlic now', 'cut'),
    ('halving the peppers', 'cut'),
    ('shredding the cabbage', 'cut'),
    ('just trimming the fat off the chicken', 'cut'),
    ('carving the roast', 'cut'),
    ("I'll get the knife into these carrots", 'cut'),
    ('hacking the pumpkin in half', 'cut'),
    ('getting the onions into rings', 'cut'),
    ('taking the big knife to the melon', 'cut'),
    # stir
    ("keeping the sauce moving so it doesn't burn", 'stir'),
    ('giving the risotto a swirl', 'stir'),
    ('going round the pot with the wooden spoon', 'stir'),
    ('swirling the milk in the pan', 'stir'),
    ('just circling the spoon through the porridge', 'stir'),
    ('let me get the spoon into the stew', 'stir'),
    ('the sauce needs a turn with the spoon', 'stir'),
    ('moving the onions around the pan', 'stir'),
    ("churning the soup so it doesn't catch", 'stir'),
    ('keeping an eye on the gravy and giving it a swish', 'stir'),
    # roll
    ("I'm getting the dough nice and thin with the pin", 'roll'),
    ('spreading the pastry out on the counter', 'roll'),
    ('pressing the dough out into a big circle', 'roll'),
    ('working the pin over the pastry', 'roll'),
    ('let me get the rolling pin on this dough', 'roll'),
    ('making the pizza base thinner', 'roll'),
    ('stretching the pasta sheet out', 'roll'),
    ('shaping the dough into a long sausage', 'roll'),
    ('evening out the pie crust', 'roll'),
    ('the pastry needs to be a lot thinner', 'roll'),
    # mix
    ('combining the eggs with the sugar', 'mix'),
    ('folding in the flour', 'mix'),
    ('tossing the salad', 'mix'),
    ('whipping the cream', 'mix'),
    ('getting the lumps out of the batter', 'mix'),
    ('creaming the butter and sugar', 'mix'),
    ('putting everything in the mixer', 'mix'),
    ('throwing it all in the blender', 'mix'),
    ('incorporating the cocoa into the batter', 'mix'),
    ('working the eggs into the flour', 'mix'),
    # peel
    ('pulling the rind off the orange', 'peel'),
    ('shelling the boiled eggs', 'peel'),
    ('zesting the lemon', 'peel'),
    ('getting the papery bits off the garlic', 'peel'),
    ('using the peeler on the cucumber', 'peel'),
    ('hulling the strawberries', 'peel'),
    ('paring the apples', 'peel'),
    ('stripping the mango', 'peel'),
    ('removing the outer layer of the onion', 'peel'),
    ('scraping the new potatoes', 'peel'),
)

KITCHEN_NEUTRAL = (
    "the broom's behind the door", 'did you buy more kitchen roll', 'pass me the peeler please',
    'the dough has to rest for an hour', "I'm waiting for the oven to heat up",
    'where did the big knife go', 'the potatoes are in the bottom drawer',
    'can you put the whisk in the dishwasher', 'the soup smells amazing', 'is the kettle on',
    "we're out of eggs", 'the floor is still wet', "open the window, it's hot",
    'my phone is ringing', 'the pastry came out too thick last time',
    'I put the onions in the fridge', 'the dustpan is under the sink',
    'this cutting board is too small', 'turn the music down a bit',
    'the mixing bowl is in the cupboard',
)

DEV2 = (
    # sweep
    ("I'm clearing the tiles of crumbs", 'sweep'),
    ('let me do a quick go round the floor with the broom', 'sweep'),
    ('getting the sand up off the lino', 'sweep'),
    ("I'm herding the dust bunnies into a pile", 'sweep'),
    ("dustpan and broom, the floor's filthy", 'sweep'),
    ('raking the crumbs together on the floor', 'sweep'),
    ("the floor under the table needs doing, it's all crumbs", 'sweep'),
    ('let me get the flour up off the floor', 'sweep'),
    # wipe
    ("I'm washing down the table", 'wipe'),
    ('going over the worktop with a wet rag', 'wipe'),
    ('drying off the draining board', 'wipe'),
    ('getting the grease off the cooker with a sponge', 'wipe'),
    ('let me mop the counter', 'wipe'),
    ('soaking up the spilled wine with paper towels', 'wipe'),
    ('doing the surfaces with the spray and a cloth', 'wipe'),
    ('the hob needs a rub with the cloth', 'wipe'),
    # cut
    ("I'm chunking the pineapple", 'cut'),
    ('shaving the parmesan', 'cut'),
    ('jointing the chicken', 'cut'),
    ("I'm doing the carrots into sticks", 'cut'),
    ('trimming the ends off the beans', 'cut'),
    ('lopping the tops off the leeks', 'cut'),
    ('the knife on the cucumber please', 'cut'),
    ("I'm making wedges out of the potatoes", 'cut'),
    # stir
    ('rotating the spoon through the soup', 'stir'),
    ('keeping the porridge going with a spoon', 'stir'),
    ('going round and round the pot with the ladle', 'stir'),
    ('the wooden spoon in the custard, slowly', 'stir'),
    ('turning over the onions in the pan', 'stir'),
    ('whirling the spoon in the cocoa', 'stir'),
    ('giving the chili a quick go round with the spoon', 'stir'),
    ('agitating the stock', 'stir'),
    # roll
    ("working the dough out till it's thin", 'roll'),
    ('the pin over the fondant, nice and even', 'roll'),
    ('getting the gingerbread dough to a quarter inch', 'roll'),
    ('making the shortbread dough flat for the cutters', 'roll'),
    ('lengthening the dough into a rope', 'roll'),
    ("I'm sheeting out the dough for the croissants", 'roll'),
    ('going over the pastry with the pin a few more times', 'roll'),
    ('making the tortillas thin and round', 'roll'),
    # mix
    ('coating the pasta in the sauce', 'mix'),
    ('marrying the oil and vinegar', 'mix'),
    ('aerating the batter', 'mix'),
    ('bringing the dough together', 'mix'),
    ('putting the ingredients through the food mixer', 'mix'),
    ('getting the flour and the water together into a batter', 'mix'),
    ('scrambling the eggs', 'mix'),
    ('the electric mixer on the cake batter', 'mix'),
    # peel
    ('podding the broad beans', 'peel'),
    ('stripping the husks off the corn', 'peel'),
    ('de-shelling the prawns', 'peel'),
    ('taking the rind off the mandarin', 'peel'),
    ('grating the rind off the lime', 'peel'),
    ('taking the outer leaves off the sprouts', 'peel'),
    ('the peeler on the parsnips', 'peel'),
    ('stripping the peel off the mango', 'peel'),
)

DEV2_NEUTRAL = (
    'the broom is in the garage', "where's the ladle", 'the pin is dusty', 'we need new sponges',
    'the pineapple is ripe', 'the pizza dough is from the shop', 'the blender is too loud',
    'who used my good knife', 'the rug is new', 'the cream is off', 'the prawns are frozen',
    'dinner is at seven', "I can't find the rolling pin", 'the sauce is too salty',
)

# Other kitchen work and talk with verbs and objects, none of the activities: written after the
# first measurement of this round, to tune the rejection on (neutral lines only).
DEV3_NEUTRAL = (
    "I'm looking for the sieve", "she's washing her hands", 'turn the oven on',
    'I opened the fridge', 'we are eating at eight', 'he dropped the plate',
    "I'm boiling water for tea", 'could you shut the drawer', "I'll check the recipe",
    "I'm heating the oil", 'let me taste the sauce', "I'm filling the pot with water",
    "I'm opening a tin of tomatoes", "I'm setting the table", "I'm putting the kettle on",
    'the timer is beeping, switch it off', "I'm washing the lettuce", 'rinse the rice',
    'pour the milk into the jug', "I'm frying the onions", 'bake it for twenty minutes',
    'let me weigh the flour', "I'm grilling the fish", "I'm toasting the bread",
    'throw the scraps in the bin', "I'm counting the eggs", 'fill the sink with hot water',
    "I'm heating up the soup", "I'm melting the butter in the pan", 'boil the potatoes',
)
