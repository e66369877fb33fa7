"""Tokens: the vocabulary (``english/lexicon.yaml``) loaded and applied, misspellings, suggested wordings."""
