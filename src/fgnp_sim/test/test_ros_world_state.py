"""The WorldState message carries a core State both ways without loss."""

from fgnp_msgs.msg import WorldState
from fgnp_sim.ros_world_state import fill_world_state, state_row
from fgnp_sim.world import State, STATE_FIELDS, World
import pytest


@pytest.mark.parametrize('seed', [0, 7])
def test_a_state_goes_into_a_message_and_back_unchanged(seed):
    world = World()
    world.reset(seed=seed, episode=3, max_steps=2)
    world.step(1.0, 2.0)
    state, _ = world.step(-0.5, 20.0)
    stamp_ns = 1_234_567_891_011
    row = state_row(fill_world_state(WorldState(), state, stamp_ns))
    assert len(row) == len(STATE_FIELDS)
    expected = state._replace(time=stamp_ns * 1e-9, wall_contact=float(state.wall_contact),
                              done=float(state.done))
    assert State(*row) == pytest.approx(expected, abs=1e-9)
