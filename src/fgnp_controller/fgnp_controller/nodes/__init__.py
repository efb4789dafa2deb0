"""
Node types of a GNP individual, and the registry that names them.

Two kinds besides the start node:

* A **judgement node** (`JudgementNode`) takes zero time: it looks at the observation and
  chooses one of its branches.
* A **processing node** (`ProcessingNode`) acts for its execution time, one call of `act` per
  control step, and changes the command: the speed (m/s) and the steering angle (rad).

Processing node types are plugins. Besides the built-in ones, any installed Python
distribution can register a type through the entry-point group
`fgnp_controller.processing_nodes`, for example in its `setup.py`::

    entry_points={'fgnp_controller.processing_nodes': [
        'my_planner = my_package.nodes:MyPlanner']}

where `MyPlanner` subclasses `ProcessingNode`. Genomes then use `"type": "my_planner"`.
Only installed entry points are loaded: nothing named in a genome is ever imported.
"""

from importlib.metadata import entry_points
from typing import NamedTuple

ENTRY_POINT_GROUP = 'fgnp_controller.processing_nodes'
START = 'start'


class CommandChange(NamedTuple):
    """What a processing node changes this step; None leaves that part of the command as is."""

    speed: float = None  # m/s
    steering: float = None  # rad, positive to the left (ccw)


NO_CHANGE = CommandChange()


class NodeContext(NamedTuple):
    """What every node of one individual shares: its genome-wide settings and models."""

    speed_levels: tuple  # m/s
    speed_thresholds: tuple  # m
    judgement_sets: dict  # type name -> tuple of (a, b, c) in the judged unit
    fuzzy_rl: object  # the Fuzzy-RL model (fgnp_controller.fql.FuzzyQModel)
    learn: bool  # online learning during the episode
    epsilon: float  # exploration rate of learning nodes
    steering_gain: float = 10.0  # 1/s: turn rate (rad/s) = steering angle (rad) x gain
    shared: dict = None  # state the nodes of one individual share, by name (None: none)
    models: dict = None  # learned node type -> its FuzzyQModel (fuzzy_rl: the pursuit model)
    learn_everywhere: bool = True  # false: learned nodes learn online only where they see
    frozen_types: frozenset = frozenset()  # learned types that stay greedy and frozen
    stop_at_goal: frozenset = frozenset()  # learned types that stand still past their goal


class JudgementNode:
    """
    Interface of a judgement node type: choose a branch from an observation, in zero time.

    Subclasses set `type_name` and implement `branch_count` and `choose`.
    """

    type_name = None
    params_schema = {'type': 'object', 'additionalProperties': False}

    def __init__(self, params, context):
        """Build the node from its genome `params` and the individual's shared context."""
        self.params = params
        self.context = context

    @classmethod
    def branch_count(cls, judgement_sets):
        """Return how many branches a node of this type has, given the genome's sets."""
        raise NotImplementedError

    def choose(self, observation, uniform, sample):
        """
        Return the index of the branch to follow.

        `uniform()` draws from U[0, 1) with the episode's seeded generator; `sample` is False
        when the largest degree should win instead of a draw.
        """
        raise NotImplementedError


class ProcessingNode:
    """
    Interface of a processing node type: observation in, change of command out.

    Subclasses set `type_name` (and `params_schema`, a JSON Schema of their `params`) and
    implement `act`. `reset` is called at the start of every episode with the episode's
    generator, `learn` (when the individual learns online and `learns` is True) at the step
    after the node acted, with the observation that followed its action.
    """

    type_name = None
    params_schema = {'type': 'object', 'additionalProperties': False}
    learns = False

    def __init__(self, params, context):
        """Build the node from its genome `params` and the individual's shared context."""
        self.params = params
        self.context = context

    def reset(self, rng):
        """Start an episode; `rng` is the episode's numpy Generator."""

    def act(self, observation):
        """Return the CommandChange for this control step."""
        raise NotImplementedError

    def learn(self, observation):
        """Learn from the observation that followed the last `act` (online learning)."""


def _builtin_types():
    from . import judgement, learned, network, processing
    types = {}
    for module in (judgement, processing, learned, network):
        for cls in module.TYPES:
            types[cls.type_name] = cls
    return types


class UnknownNodeType(LookupError):
    """A node type that is neither built in nor registered through an entry point."""


_registry = None
_broken = {}


def registry(reload=False):
    """Return {type name: class} of every known node type: built-ins, then entry points."""
    global _registry
    if _registry is None or reload:
        types = _builtin_types()
        _broken.clear()
        for point in entry_points(group=ENTRY_POINT_GROUP):
            if point.name in types or point.name == START:
                continue  # a plugin never replaces a built-in type
            try:
                cls = point.load()
            except Exception as error:  # noqa: B902 (a broken plugin must not break others)
                _broken[point.name] = f'{point.value} failed to load: {error}'
                continue
            if isinstance(cls, type) and issubclass(cls, ProcessingNode):
                types[point.name] = cls
            else:
                _broken[point.name] = f'{point.value} is not a ProcessingNode subclass'
        _registry = types
    return _registry


def node_class(type_name):
    """Return the class of a node type, or raise UnknownNodeType with the reason."""
    types = registry()
    if type_name in types:
        return types[type_name]
    if type_name in _broken:
        raise UnknownNodeType(f"node type '{type_name}': {_broken[type_name]}")
    raise UnknownNodeType(f"unknown node type '{type_name}'")
