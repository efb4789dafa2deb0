"""
The simulator's settings: one table of names, defaults, SI units and ranges.

The ROS node declares its parameters from this table and `config/sim.yaml` holds the same
names, so the descriptors, the validation and the documentation cannot drift apart.
"""

from dataclasses import dataclass, fields, replace
import math

BALL_MODES = ('passive', 'kicked')
RUN_MODES = ('realtime', 'lockstep')


@dataclass(frozen=True)
class Setting:
    """One setting: default, unit, inclusive range (numbers) or choices (strings)."""

    name: str
    default: object
    unit: str
    description: str
    low: float = None
    high: float = None
    choices: tuple = None
    integer: bool = False
    read_only: bool = False  # a start-up setting: a change at run time is refused

    def check(self, value):
        """Return None when `value` is acceptable, else the reason it is not."""
        if self.choices is not None:
            if value not in self.choices:
                return f'{self.name} must be one of {", ".join(self.choices)}, got {value!r}'
            return None
        if isinstance(self.default, bool):
            if not isinstance(value, bool):
                return f'{self.name} must be true or false, got {value!r}'
            return None
        if isinstance(self.default, str):
            if not isinstance(value, str):
                return f'{self.name} must be a string, got {value!r}'
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return f'{self.name} must be a number, got {value!r}'
        if self.integer and not float(value).is_integer():
            return f'{self.name} must be a whole number, got {value!r}'
        if not math.isfinite(value) or not self.low <= value <= self.high:
            return (f'{self.name} must be in [{self.low}, {self.high}] {self.unit}, '
                    f'got {value!r}')
        return None


def _num(name, default, unit, low, high, description, integer=False):
    return Setting(name, default, unit, description, low=low, high=high, integer=integer)


# World settings (the physics core reads these).
WORLD_SETTINGS = (
    _num('field_length', 1.50, 'm', 0.5, 10.0, 'Inner length of the walled field, along x.'),
    _num('field_width', 1.30, 'm', 0.5, 10.0, 'Inner width of the walled field, along y.'),
    Setting('corner_triangles', False, '', 'Fill the four corners with 45-degree triangles.'),
    _num('corner_size', 0.07, 'm', 0.0, 0.5, 'Leg length of a corner triangle.'),
    _num('robot_size', 0.075, 'm', 0.02, 0.5, 'Side of the square robot.'),
    _num('robot_mass', 0.5, 'kg', 0.01, 100.0, 'Mass of the robot.'),
    _num('wheel_base', 0.065, 'm', 0.01, 0.5, 'Distance between the two wheels.'),
    _num('max_wheel_speed', 2.0, 'm/s', 0.01, 20.0,
         'Wheel speed limit; a command beyond it is scaled down, keeping its curvature.'),
    _num('max_linear_speed', 2.0, 'm/s', 0.01, 20.0, 'Commanded linear speed limit.'),
    _num('max_angular_speed', 20.0, 'rad/s', 0.01, 200.0, 'Commanded turn rate limit.'),
    _num('max_acceleration', 8.0, 'm/s^2', 0.1, 1000.0,
         'Traction and motor limit: each wheel pushes with at most robot_mass times this / 2 '
         '(the turn comes from the two wheel forces).'),
    _num('ball_diameter', 0.0427, 'm', 0.005, 0.5, 'Ball diameter (a golf ball).'),
    _num('ball_mass', 0.046, 'kg', 0.001, 10.0, 'Ball mass.'),
    _num('ball_rolling_resistance', 0.05, '', 0.0, 1.0,
         'Rolling resistance coefficient: the ball decelerates by this times g.'),
    _num('ball_elasticity', 0.8, '', 0.0, 1.0, 'Restitution of the ball (times the other).'),
    _num('wall_elasticity', 0.9, '', 0.0, 1.0, 'Restitution of the walls.'),
    _num('robot_elasticity', 0.3, '', 0.0, 1.0, 'Restitution of the robot body.'),
    _num('friction', 0.4, '', 0.0, 2.0, 'Coulomb friction between shapes in contact.'),
    _num('control_period', 1.0 / 60.0, 's', 0.001, 1.0, 'Duration of one control step.'),
    _num('substeps', 4, '', 1, 100, 'Physics substeps per control step.', integer=True),
    Setting('ball_mode', 'passive', '',
            'passive: the ball moves only when hit; kicked: random impulses from the seed.',
            choices=BALL_MODES),
    _num('kick_rate', 0.5, '1/s', 0.0, 100.0, 'Mean number of random kicks per second.'),
    _num('kick_speed', 1.0, 'm/s', 0.0, 10.0, 'Largest speed change a kick gives the ball.'),
    _num('start_wall_clearance', 0.10, 'm', 0.0, 1.0,
         'Random starts keep robot and ball centres this far from the walls.'),
    _num('start_separation', 0.30, 'm', 0.0, 5.0,
         'Random starts keep robot and ball centres this far apart.'),
)

# Node settings (the ROS node reads these; they do not change the physics).
NODE_SETTINGS = (
    Setting('mode', 'realtime', '',
            'realtime: step on a timer; lockstep: one step per cmd_vel.', choices=RUN_MODES),
    Setting('max_steps', 1000, '', 'Length of the episode started at start-up, in control '
            'steps (0: unlimited); each reset gives its own.', low=0, high=2 ** 31 - 1,
            integer=True, read_only=True),
    Setting('seed', 0, '', 'Seed of the episode started at start-up.', low=0,
            high=2 ** 63 - 1, integer=True, read_only=True),
    # The default is the root namespace's: a simulator in any other namespace defaults to
    # false (`clock_setting`), so that of several side by side only one owns /clock.
    Setting('publish_clock', True, '', 'Publish the simulation time on /clock (default: true '
            'in the root namespace, false in any other).'),
    Setting('use_stamped_velocity', False, '', 'cmd_vel is geometry_msgs/TwistStamped (as '
            "Jazzy's diff_drive_controller speaks it), not Twist.", read_only=True),
    _num('command_timeout', 0.5, 's', 0.01, 60.0,
         'Realtime mode: stop the robot when no cmd_vel came for this long.'),
)

SETTINGS = {s.name: s for s in WORLD_SETTINGS + NODE_SETTINGS}


def node_settings(namespace):
    """Return NODE_SETTINGS for a simulator in `namespace`: publish_clock only in the root."""
    return tuple(replace(s, default=namespace == '/') if s.name == 'publish_clock' else s
                 for s in NODE_SETTINGS)


def world_setting(name, description, read_only=False):
    """Return world setting `name` for another node: its default, unit and range, one source."""
    return replace(SETTINGS[name], description=description, read_only=read_only)


def _default(name):
    return SETTINGS[name].default


@dataclass(frozen=True)
class WorldConfig:
    """
    Physical settings of the field; every length in m, mass in kg, time in s.

    The defaults are the table's (WORLD_SETTINGS), their one source.
    """

    field_length: float = _default('field_length')
    field_width: float = _default('field_width')
    corner_triangles: bool = _default('corner_triangles')
    corner_size: float = _default('corner_size')
    robot_size: float = _default('robot_size')
    robot_mass: float = _default('robot_mass')
    wheel_base: float = _default('wheel_base')
    max_wheel_speed: float = _default('max_wheel_speed')
    max_linear_speed: float = _default('max_linear_speed')
    max_angular_speed: float = _default('max_angular_speed')
    max_acceleration: float = _default('max_acceleration')
    ball_diameter: float = _default('ball_diameter')
    ball_mass: float = _default('ball_mass')
    ball_rolling_resistance: float = _default('ball_rolling_resistance')
    ball_elasticity: float = _default('ball_elasticity')
    wall_elasticity: float = _default('wall_elasticity')
    robot_elasticity: float = _default('robot_elasticity')
    friction: float = _default('friction')
    control_period: float = _default('control_period')
    substeps: int = _default('substeps')
    ball_mode: str = _default('ball_mode')
    kick_rate: float = _default('kick_rate')
    kick_speed: float = _default('kick_speed')
    start_wall_clearance: float = _default('start_wall_clearance')
    start_separation: float = _default('start_separation')

    def __post_init__(self):
        """Refuse a value outside its range, naming the setting."""
        for item in fields(self):
            problem = SETTINGS[item.name].check(getattr(self, item.name))
            if problem:
                raise ValueError(problem)
        if 2 * self.start_wall_clearance >= min(self.field_length, self.field_width):
            raise ValueError('start_wall_clearance leaves no room on the field')

    @classmethod
    def from_mapping(cls, values):
        """Build a config from a mapping, ignoring keys that are not world settings."""
        names = {item.name for item in fields(cls)}
        return cls(**{k: v for k, v in values.items() if k in names})

    def as_dict(self):
        """Return the settings as a plain dict."""
        return {item.name: getattr(self, item.name) for item in fields(self)}
