# Suite 'generalisation_c' tasks the offline planner does not pass yet (tests/planning/test_suite_generalisation.py
# runs them as strict xfails). Remove a line when the task passes (scripts/corpus_not_yet.py
# rewrites the list). WRONG marks a wrong execution (a plan the checker rejects): the worst
# outcome, to be fixed first.
GC05: 'refused: ''cool'' is not something this cell can do; the cell can only pick cubes up and place them on plates, on other cubes or on free surface spots (sort, mov'
GC07: 'refused: could not understand the instruction from ''put the secondly color cubes on'' on (no rule of the offline grammar accounts for these words; it got as far'
GC08: 'refused: could not understand the instruction from ''blue ones first , please :'' on (no rule of the offline grammar accounts for these words; it got as far as '''
GC11: 'refused: could not understand the instruction from ''build a stack on the blue'' on (no rule of the offline grammar accounts for these words; it got as far as ''t'
GC20: 'refused: could not understand the instruction from ''with matching colors , one color'' on (no rule of the offline grammar accounts for these words)'
GC21: 'refused: could not understand the instruction from ''i went every cube on the'' on (no rule of the offline grammar accounts for these words; it got as far as ''we'
GC22: 'refused: the word ''sits'' is not in the planner''s vocabulary; did you mean ''its'' or ''sets''?'
GC26: 'refused: the word ''coloured'' is not in the planner''s vocabulary; did you mean ''coloured'' or ''colour'' or ''colours''?'
GC28: 'refused: could not understand the instruction from ''to the blue cube in the'' on (no rule of the offline grammar accounts for these words; it got as far as ''in'''
GC29: 'refused: the instruction does not say where ''all the red cubes in the bottom zone'' should go'
GC31: 'refused: the word "i''d" is not in the planner''s vocabulary'
GC34: 'refused: could not understand the instruction from ''everything except the blues goes to'' on (no rule of the offline grammar accounts for these words; it got as'
GC39: 'refused: could not understand the instruction from ''move the storage stack to the'' on (no rule of the offline grammar accounts for these words; it got as far a'
GC40: 'refused: ''flip'' is not something this cell can do; the cell can only pick cubes up and place them on plates, on other cubes or on free surface spots (sort, mov'
GC42: 'refused: the word "what''s" is not in the planner''s vocabulary; did you mean ''what''?'
GC45: 'refused: the word ''actually'' is not in the planner''s vocabulary'
GC47: 'refused: could not understand the instruction from ''do the same with the other'' on (no rule of the offline grammar accounts for these words; it got as far as '''
GC48: 'refused: the cell has no ''arm'': it only has red, green and blue cubes, four plates and five surface zones'
GC49: 'refused: the word ''line'' is not in the planner''s vocabulary; did you mean ''like'' or ''nine''?'
