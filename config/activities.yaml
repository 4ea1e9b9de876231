# The activity classes: label, the verb that names it (audio model), and synonyms (optional).
# Class lists come from here and from model files, never from code.
activities:
  - {label: sweep, verb: sweep, synonyms: [brush]}
  - {label: wipe, verb: wipe, synonyms: [clean, scrub, polish]}
  - {label: cut, verb: cut, synonyms: [chop, slice, dice]}
  - {label: stir, verb: stir, synonyms: []}
  - {label: roll, verb: roll, synonyms: [flatten]}
  - {label: mix, verb: mix, synonyms: [whisk, blend, beat]}
  - {label: peel, verb: peel, synonyms: [skin]}
