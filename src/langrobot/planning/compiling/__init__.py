"""Task program + world model -> skill plan (docs/task-programs.md)."""
