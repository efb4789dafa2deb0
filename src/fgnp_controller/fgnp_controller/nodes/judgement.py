"""Built-in judgement node types: fuzzy judgements of the ball and the walls, the nearest wall."""

from bisect import bisect_right

from fgnp_sim.observation import WALL_NAMES

from . import JudgementNode
from ..behaviours import ball_wall_distance, BY_WALL
from ..fuzzy import membership


class FuzzyJudgement(JudgementNode):
    """
    Judge one observed quantity with the genome's fuzzy sets of the type, one branch per set.

    The branch is drawn with probability equal to the normalised membership degree (Sendari
    et al.); with sampling off, the largest degree wins (the first of equals). Subclasses set
    `type_name` and `quantity`, the Observation field judged.
    """

    quantity = None
    default_sets = None  # [(name, (a, b, c))] in the judged unit, for genomes that lack sets

    def __init__(self, params, context):
        """Take the fuzzy sets for this type from the context."""
        super().__init__(params, context)
        self.sets = tuple(context.judgement_sets[self.type_name])
        self._judged = None  # the Observation last judged, and what it gave:
        self._total = self._largest = self._fixed = self._cumulative = None
        self._last = len(self.sets) - 1

    @classmethod
    def branch_count(cls, judgement_sets):
        """Return one branch per fuzzy set of this type."""
        return len(judgement_sets.get(cls.type_name, ()))

    def measure(self, observation):
        """Return the judged quantity of an Observation (its field `quantity`)."""
        return getattr(observation, self.quantity)

    def choose(self, observation, uniform, sample):
        """Draw (or pick the largest) branch by membership of the judged quantity."""
        if observation is not self._judged:
            self._judge(observation)
        if self._fixed is not None:
            return self._fixed
        if not sample:
            return self._largest
        # The first branch whose cumulative degree exceeds the draw; the last one for a draw
        # that rounding puts at the top end.
        return min(bisect_right(self._cumulative, uniform() * self._total), self._last)

    def _judge(self, observation):
        # Once per observation: a judgement-only cycle visits a node many times in one step.
        x = self.measure(observation)
        degrees = [membership(a, b, c, x) for a, b, c in self.sets]
        total = sum(degrees)
        self._judged = observation
        self._total = total
        self._fixed = None
        if total <= 0.0:
            # Sets that leave a gap: the set whose peak is nearest decides.
            self._fixed = min(range(len(self.sets)), key=lambda i: abs(self.sets[i][1] - x))
            return
        self._largest = degrees.index(max(degrees))
        cumulative, running = [], 0.0
        for degree in degrees:
            running += degree
            cumulative.append(running)
        self._cumulative = cumulative


class BallAngle(FuzzyJudgement):
    """Judge `angle_to_ball` (rad): the paper's five sets (genome.DEFAULT_JUDGEMENT_SETS)."""

    type_name = 'ball_angle'
    quantity = 'angle_to_ball'


class BallDistance(FuzzyJudgement):
    """
    Judge `distance_to_ball` (m): near, middle, far (not one of the paper's node types).

    A node type of the shadowing variant (config/genome_shadow.yaml): it lets the GNP switch
    between approaching the ball and circling it.
    """

    type_name = 'ball_distance'
    quantity = 'distance_to_ball'
    default_sets = (('near', (0.0, 0.0, 0.20)), ('middle', (0.0, 0.20, 0.50)),
                    ('far', (0.20, 0.50, 0.50)))


class WallDistance(FuzzyJudgement):
    """
    Judge `distance_to_wall` (m), to the nearest wall: near, middle, far (not the paper's).

    Near is within 18 cm (fading out at 19 cm), before the 15 cm band Algorithm 1 punishes:
    with escape_wall it lets the GNP leave the band before it costs; far is clear of it.
    """

    type_name = 'wall_distance'
    quantity = 'distance_to_wall'
    default_sets = (('near', (0.18, 0.18, 0.19)), ('middle', (0.18, 0.19, 0.25)),
                    ('far', (0.19, 0.25, 0.25)))


class BallWallDistance(FuzzyJudgement):
    """
    Judge the ball's distance (m) to the wall nearest it: near, middle, far (not the paper's).

    Near is within 25 cm (`behaviours.BY_WALL`), where hold_ball's circle round the ball
    crosses the 15 cm band and stand_off is the node to hold it; far is clear of it.
    """

    type_name = 'ball_wall_distance'
    default_sets = (('near', (BY_WALL, BY_WALL, BY_WALL + 0.01)),
                    ('middle', (BY_WALL, BY_WALL + 0.01, BY_WALL + 0.1)),
                    ('far', (BY_WALL + 0.01, BY_WALL + 0.1, BY_WALL + 0.1)))

    def measure(self, observation):
        """Return the ball's distance (m) to the wall nearest it, from the observation."""
        return ball_wall_distance(observation)


class NearestWall(JudgementNode):
    """Judge which wall is nearest: four branches, N, E, S, W."""

    type_name = 'nearest_wall'

    @classmethod
    def branch_count(cls, judgement_sets):
        """Return four branches, one per wall."""
        return len(WALL_NAMES)

    def choose(self, observation, uniform, sample):
        """Follow the branch of the nearest wall."""
        return observation.nearest_wall


TYPES = (BallAngle, BallDistance, WallDistance, BallWallDistance, NearestWall)
