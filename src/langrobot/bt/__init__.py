"""Plan JSON -> Behaviour Tree -> ticks on the cell -> run record (docs/execution.md).

Modules: :mod:`~langrobot.bt.builder` (plan to tree), :mod:`~langrobot.bt.executor`
(``SimExecutor``), :mod:`~langrobot.bt.blackboard` (one namespace per run),
:mod:`~langrobot.bt.record` (the run record, tree views), :mod:`~langrobot.bt.watch`
(ready-made execution hooks). Nothing is imported here, so ``import langrobot.bt``
does not load MuJoCo.
"""
