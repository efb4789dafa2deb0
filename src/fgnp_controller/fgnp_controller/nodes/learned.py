"""
Fuzzy-RL processing nodes: a learned behaviour (`fgnp_controller.behaviours`) run by its model.

Greedy and frozen during evolution; epsilon-greedy and learning online from the behaviour's
own reward when the individual learns (test mode), in the states its training episodes cover
(not past its goal, `Behaviour.done`) and, with the genome's `online_learning: where_seen`,
only where its reward depends on nothing its inputs do not see (`Behaviour.sees`); a type the
genome lists in `frozen_types` stays greedy and frozen in test mode (a diagnosis), and one it
lists in `stop_at_goal` commands a stop where its goal is reached. Every
instance of a type in an individual shares the individual's one model of that type
(`NodeContext.models`).
"""

from . import CommandChange, ProcessingNode
from .. import behaviours

# What a node of a type in the genome's `stop_at_goal` commands past its episode's end: stand
# still (the speed level and steering the next node keeps are 0 too).
STOP_COMMAND = CommandChange(speed=0.0, steering=0.0)


class LearnedBehaviour(ProcessingNode):
    """A processing node that runs one behaviour's Fuzzy-RL model; subclasses name it."""

    behaviour = None  # a behaviours.Behaviour
    learns = True

    def __init__(self, params, context):
        """Bind the individual's model of this type."""
        super().__init__(params, context)
        self.model = context.models[self.type_name]
        self.gain = context.steering_gain
        self.rng = None
        self.pending = None
        self.learning = context.learn and self.type_name not in context.frozen_types
        self.stops_at_goal = self.type_name in context.stop_at_goal

    @classmethod
    def has_goal(cls):
        """Tell whether the behaviour has a goal state (`Behaviour.done`) to stop at."""
        return cls.behaviour.done is not behaviours.never_done

    def reset(self, rng):
        """Keep the episode's generator for exploration."""
        self.rng = rng
        self.pending = None

    def act(self, observation):
        """Act by the model: greedily, or epsilon-greedily when learning."""
        behaviour, context = self.behaviour, self.context
        # Past its episode's end no training episode fired the rules that would act there
        # (what approach_field does there: docs/results.md, arm (x)); where the genome says
        # so, the node stands still instead. Speed and steering both 0: a node after it that
        # sets only the steering (fuzzy_rl) turns on the spot until one sets a speed.
        if self.stops_at_goal and behaviour.done(observation):
            return STOP_COMMAND
        x = behaviour.features(observation)
        # Past its goal the node acts greedily and learns nothing: no training episode
        # starts there, so what follows says nothing about its behaviour. Nor, learning only
        # where it sees, where its reward holds what its inputs cannot tell.
        if self.learning and not behaviour.done(observation) and (
                context.learn_everywhere or behaviour.sees(observation)):
            outputs, firing = self.model.explore(x, self.rng, context.epsilon)
            change = behaviour.command(observation, outputs, self.gain)
            self.pending = (observation, firing, change)
            return change
        return behaviour.command(observation, self.model.greedy(x), self.gain)

    def learn(self, observation):
        """Update the model from the step that followed the last action."""
        if self.pending is not None:
            before, firing, change = self.pending
            self.pending = None
            if not (self.context.learn_everywhere or self.behaviour.sees(observation)):
                return  # the step led where the reward holds what the inputs cannot see
            reward, ended = self.behaviour.reward(before, observation, change)
            self.model.update(firing, self.behaviour.features(observation), reward, ended)


class FuzzyRL(LearnedBehaviour):
    """The paper's pre-trained Fuzzy-RL ball-pursuit system: angle_to_ball in, steering out."""

    type_name = 'fuzzy_rl'
    behaviour = behaviours.PURSUIT


class ApproachBall(LearnedBehaviour):
    """Approach the ball fast and brake to S1 beside it (speed and turn rate)."""

    type_name = 'approach_ball'
    behaviour = behaviours.APPROACH_BALL


class HoldBall(LearnedBehaviour):
    """Circle the ball at about 8 cm at S1 without touching it (speed and turn rate)."""

    type_name = 'hold_ball'
    behaviour = behaviours.HOLD_BALL


class EscapeWall(LearnedBehaviour):
    """Turn away from a near wall and leave its band, on the spot where it must."""

    type_name = 'escape_wall'
    behaviour = behaviours.ESCAPE_WALL


class ShadowBall(LearnedBehaviour):
    """Keep beside the ball anywhere on the field, walls included (speed and turn rate)."""

    type_name = 'shadow_ball'
    behaviour = behaviours.SHADOW_BALL


class ApproachField(LearnedBehaviour):
    """Approach the ball anywhere on the field, walls seen; back off a wall it faces."""

    type_name = 'approach_field'
    behaviour = behaviours.APPROACH_FIELD


class StandOff(LearnedBehaviour):
    """Keep beside a ball that lies by a wall, out of the 15 cm band: stand off facing away."""

    type_name = 'stand_off'
    behaviour = behaviours.STAND_OFF


PAPER_TYPES = (FuzzyRL,)
TYPES = (FuzzyRL, ApproachBall, HoldBall, EscapeWall, ShadowBall, ApproachField, StandOff)
