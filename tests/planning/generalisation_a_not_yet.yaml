# Suite 'generalisation_a' tasks the offline planner does not pass yet (tests/planning/test_suite_generalisation.py
# runs them as strict xfails). Remove a line when the task passes (scripts/corpus_not_yet.py
# rewrites the list). WRONG marks a wrong execution (a plan the checker rejects): the worst
# outcome, to be fixed first.
GA09: 'refused: the word "i''d" is not in the planner''s vocabulary'
GA14: 'refused: could not understand the instruction from ''doing the right zone first .'' on (no rule of the offline grammar accounts for these words; it got as far as'
GA16: 'refused: could not understand the instruction from ''to the storage area except the'' on (no rule of the offline grammar accounts for these words)'
GA31: 'refused: could not understand the instruction from ''in the top zone .'' on (no rule of the offline grammar accounts for these words)'
GA35: 'refused: keeping ''one green cube'' where it is, and not the other green cubes, is not supported: name the cubes to keep by colour, zone or plate'
