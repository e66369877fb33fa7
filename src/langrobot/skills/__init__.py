"""The six skills of the registry as py_trees behaviours (thesis Table 1), one module each.

:mod:`~langrobot.skills.skill` holds the frame they share; the registry's
``class:`` names each skill's module and class.
"""
