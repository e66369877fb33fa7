"""The symbolic world model: locations, scenes, the state and the effect of every skill (pure Python)."""
