# Suite 'generalisation_b' tasks the offline planner does not pass yet (tests/planning/test_suite_generalisation.py
# runs them as strict xfails). Remove a line when the task passes (scripts/corpus_not_yet.py
# rewrites the list). WRONG marks a wrong execution (a plan the checker rejects): the worst
# outcome, to be fixed first.
GB01: 'refused: could not understand the instruction from ''be so mind as to put'' on (no rule of the offline grammar accounts for these words) (read ''kind'' as ''mind'')'
GB03: 'refused: the word ''different'' is not in the planner''s vocabulary'
GB05: 'refused: could not understand the instruction from ''build a tower of all six'' on (no rule of the offline grammar accounts for these words; it got as far as ''al'
GB09: 'refused: could not understand the instruction from ''leave one blue cube on the'' on (no rule of the offline grammar accounts for these words)'
GB11: 'refused: the word "stack''s" is not in the planner''s vocabulary; did you mean ''stacks''?'
GB13: 'refused: could not understand the instruction from ''bottom .'' on (no rule of the offline grammar accounts for these words) (read ''very'' as ''every'')'
GB14: 'refused: could not understand the instruction from ''build one stack per color on'' on (no rule of the offline grammar accounts for these words; it got as far as'
GB15: 'refused: could not understand the instruction from ''of its color .'' on (no rule of the offline grammar accounts for these words)'
GB20: 'refused: the instruction does not say where ''the blue cubes in the right zone'' should go'
GB24: 'refused: could not understand the instruction from ''leave the plates as they are'' on (no rule of the offline grammar accounts for these words; it got as far as'
GB25: 'refused: the instruction does not say where ''red'' should go'
GB32: 'refused: the word "colour''s" is not in the planner''s vocabulary; did you mean ''colours'' or ''colors'' or ''colour''?'
