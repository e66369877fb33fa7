"""The offline planner's English: grammar files, vocabulary (lexicon.yaml), actions and phrase rules."""
