"""The plan contract: the skill registry, the plan schema derived from it, and the validator.

This layer sits between ``world`` and everything that produces or consumes
plans (skills, bt, planning): it needs only the registry file and the world
model, so the executor can validate a plan without importing any planner.
"""
