"""Scenario modes: ``faithful`` (the thesis, the default) and the ``improved`` preset.

``mode:=improved`` on scenario.launch (and run_scenario, batch) loads config/improved.yaml into
``/scenario/improved``. A node reads each option the preset may change with ``option(ctx, name)``:
its own ``~name`` (from config/mission.yaml or trust.yaml, where the faithful default and a
comment live) is always read and checked at start-up, and ``/scenario/improved/name``, when the
preset sets it, overrides it. ``mode:=PATH.yaml`` loads another file of the same format instead
(to measure one option alone). So the faithful mode never looks at the preset, and a bad value in
either file stops the node with one line naming the parameter.
"""
MODES = ('faithful', 'improved')
OVERLAY = '/scenario/improved/'


def mode(ctx):
    """The scenario's mode (/scenario/mode; a run without it is faithful); ParamError if unknown."""
    if not ctx.has_param('/scenario/mode'):
        return MODES[0]
    value = ctx.param('/scenario/mode', kind=str)
    if value.endswith('.yaml'):
        return value        # one option's overlay, loaded by the launch like the preset
    return ctx.param('/scenario/mode', kind=str, choices=MODES)


def option(ctx, name, **check):
    """The value of option ``name`` for this node (see the module docstring)."""
    mode(ctx)
    value = ctx.param('~' + name, **check)
    if ctx.has_param(OVERLAY + name):
        value = ctx.param(OVERLAY + name, **check)
    return value
