"""
Declare ROS parameters from a table of `Setting`s, with descriptors that state unit and range.

ROS code: the nodes of every FGNP package use it, the cores never do.
"""

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)


def descriptor(setting):
    """Build the ParameterDescriptor of a Setting: description with unit, and its range."""
    unit = f' [{setting.unit}]' if setting.unit else ''
    result = ParameterDescriptor(description=setting.description + unit,
                                 read_only=setting.read_only)
    if setting.choices is not None:
        result.additional_constraints = 'one of: ' + ', '.join(setting.choices)
    elif isinstance(setting.default, (bool, str)):
        pass
    elif setting.integer:
        result.integer_range = [IntegerRange(
            from_value=int(setting.low), to_value=int(setting.high), step=0)]
    else:
        result.floating_point_range = [FloatingPointRange(
            from_value=float(setting.low), to_value=float(setting.high), step=0.0)]
    return result


def declare_settings(node, settings):
    """
    Declare every setting on the node; return {name: value} as set at start-up.

    A start-up value that a Setting rejects raises ValueError with the reason.
    """
    values = {}
    for setting in settings:
        default = setting.default
        if not setting.integer and isinstance(default, int) and not isinstance(default, bool):
            default = float(default)
        node.declare_parameter(setting.name, default, descriptor(setting))
        values[setting.name] = node.get_parameter(setting.name).value
        problem = setting.check(values[setting.name])
        if problem:
            raise ValueError(problem)
    return values


def validating_callback(settings, on_valid=None):
    """
    Return a set-parameters callback that refuses what a Setting rejects, with the reason.

    `on_valid(changes)` may refuse a consistent-looking change by returning a reason
    string; it only checks (the change is applied afterwards, by `applying_callback`).
    Read-only settings are refused by rclpy itself, naming the parameter.
    """
    table = {s.name: s for s in settings}

    def callback(parameters):
        changes = {}
        for parameter in parameters:
            setting = table.get(parameter.name)
            if setting is None:
                continue
            problem = setting.check(parameter.value)
            if problem:
                return SetParametersResult(successful=False, reason=problem)
            changes[parameter.name] = parameter.value
        if on_valid is not None and changes:
            problem = on_valid(changes)
            if problem:
                return SetParametersResult(successful=False, reason=problem)
        return SetParametersResult(successful=True)

    return callback


def applying_callback(settings, apply):
    """Return a post-set-parameters callback: `apply({name: value})` of accepted changes."""
    names = {s.name for s in settings}

    def callback(parameters):
        changes = {p.name: p.value for p in parameters if p.name in names}
        if changes:
            apply(changes)

    return callback
