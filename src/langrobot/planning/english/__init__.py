"""The offline planner's English: the vocabulary (lexicon.yaml) as data."""
