# The activity classes: label, the verb that names it (audio model), and synonyms (optional).
# tools / objects (optional): nouns of its common tools and of the things it works on; the audio
# classifier reads them (and WordNet's kinds of them: a cleaver is a knife) when a line names no
# class verb ("now the rolling pin"), and the speech prompt may name them.
# Class lists come from here and from model files, never from code.
activities:
  - label: sweep
    verb: sweep
    synonyms: [brush]
    tools: [broom, dustpan, dust pan, sweeper, push broom, hand brush]
    objects: [floor, crumb, dust, dirt, debris, grit, sand, litter, sawdust, fluff, patio, porch,
              path, hallway, tile, lino, linoleum, deck, garage, driveway, doorstep]
  - label: wipe
    verb: wipe
    synonyms: [clean, scrub, polish]
    tools: [cloth, rag, sponge, dishcloth, tea towel, paper towel, kitchen roll, kitchen paper,
            duster, wipe, mop, spray, scourer, scouring pad, flannel, chamois, tissue,
            microfibre, kitchen towel, squeegee]
    objects: [counter, worktop, countertop, table, surface, hob, stove top, spill, stain, smudge,
              smear, splash, grease, fingerprint, mess, bench, benchtop, breakfast bar,
              splashback, draining board, sideboard, placemat, drip, splatter, gunk, grime]
  - label: cut
    verb: cut
    synonyms: [chop, slice, dice]
    tools: [knife, cleaver, scissors, mandoline, slicer, chopping board, cutting board, blade,
            shears, pizza cutter, pizza wheel, cheese wire]
    objects: [wedge, chunk, cube, strip, ring, baton, matchstick, sliver, quarter]
  - label: stir
    verb: stir
    synonyms: []
    tools: [spoon, wooden spoon, ladle, spatula, stirrer, swizzle stick, pan, pot, saucepan,
            paddle, chopstick, spurtle]
    objects: [soup, sauce, stew, risotto, porridge, custard, gravy, curry, caramel, chili]
  - label: roll
    verb: roll
    synonyms: [flatten]
    tools: [rolling pin, pin, pasta machine, roller]
    objects: [dough, pastry, fondant, marzipan, crust, pie crust, pizza base, pasta sheet, tortilla,
              filo, phyllo, shortcrust, sugar paste, sugarpaste, chapati]
  - label: mix
    verb: mix
    synonyms: [whisk, blend, beat]
    tools: [mixer, food mixer, blender, food processor, mixing bowl, dough hook, processor,
            liquidiser, beater, frother]
    objects: [batter, ingredients, cake mix, dressing, smoothie, vinaigrette, mayonnaise, meringue]
  - label: peel
    verb: peel
    synonyms: [skin]
    tools: [peeler, potato peeler, zester, paring knife, parer]
    objects: [rind, peel, skin, shell, husk, pod, zest, pith, eggshell]
