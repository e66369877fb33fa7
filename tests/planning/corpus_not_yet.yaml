# Corpus tasks the offline planner does not pass yet (tests/planning/test_suite_corpus.py
# runs them as strict xfails). Remove a line when the task passes (scripts/corpus_not_yet.py
# rewrites the list). WRONG marks a wrong execution (a plan the checker rejects): the worst
# outcome, to be fixed first.
C050: 'refused: could not understand the instruction from ''in the center .'' on (no rule of the offline grammar accounts for these words)'
C070: 'refused: a 3-cube stack cannot have the 2 colours green and blue'
C083: 'refused: could not understand the instruction from ''build a tower on the green'' on (no rule of the offline grammar accounts for these words; it got as far as '''
C121: 'refused: keeping ''one red cube'' where it is, and not the other red cubes, is not supported: name the cubes to keep by colour, zone or plate'
C125: 'refused: could not understand the instruction from ''keep one in the center .'' on (no rule of the offline grammar accounts for these words)'
C132: 'refused: keeping ''two green cubes'' where it is, and not the other green cubes, is not supported: name the cubes to keep by colour, zone or plate'
C147: 'refused: could not understand the instruction from ''clear every zone : put the'' on (no rule of the offline grammar accounts for these words; it got as far as '''
C219: 'refused: could not understand the instruction from ''make two stacks of 3 :'' on (no rule of the offline grammar accounts for these words; it got as far as ''gree'
C227: 'refused: could not understand the instruction from ''leave the one in the right'' on (no rule of the offline grammar accounts for these words; it got as far as '''
C245: 'refused: ''red plane and green plane and blue plane'' is not a place a cube can be put'
C249: 'refused: ''the green one'' is ambiguous: the scene has 2 such cubes; say which one (by zone or stack) or say ''one'''
