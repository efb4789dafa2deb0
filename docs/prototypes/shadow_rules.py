"""
Prototype of arm (d) as good as rules can be (issue 11): shadow the ball without touching it.

Not part of the packages and not tested: a research note for the next step. With the
observations a GNP node sees (angle and distance to the ball, the wall distances, heading):
approach at S4/S3 and brake to S1 within `brake` m; orbit the ball at `r0` m (bearing held
at +-90 degrees by a feed-forward v sin(b) / d plus `gain` x error, the wanted bearing
90 - atan(k (d - r0)) degrees, so the distance never grows on the way in); where the orbit
point `look` rad ahead would come within `clearance` m of a wall, stop, turn on the spot
(the distance stays) and orbit the other way; a ball behind turns the robot on the spot.

On 20 held-out episodes (seed 424242, test stream) with the defaults and gain 12, brake
0.4: mean 3,541, zero wall contacts, mean distance 0.12 m, 0.7 % of steps within 15 cm of
a wall; 5,100 to 7,600 where the ball lies in the open, -2,500 to -3,800 where the arc is
short (the stop-turn-orbit cycle costs moving-away steps). Run:
`python docs/prototypes/shadow_rules.py 20 "{'gain': 12.0, 'brake': 0.4}"` after
`source scripts/env.sh`.
"""

import ast
import math
import sys

from fgnp_sim.observation import wrap_angle

class Shadow:
    learn_online = False
    def __init__(self, r0=0.085, k=20.0, gain=8.0, clearance=0.21, look=0.6, spin=2.0, spin_err=0.8, brake_steps=6, levels=(0.5, 1.0, 1.5, 2.0), limit=20.0, brake=0.2):
        self.r0, self.k, self.gain, self.clear, self.look, self.levels, self.limit, self.brake = r0, k, gain, clearance, look, levels, limit, brake
        self.spin = spin
        self.spin_err = spin_err
        self.brake_steps = brake_steps
    def reset(self, seed):
        self.side = 0; self.since_flip = 100; self.braking = 0
    def finish(self, o): pass
    def _wall_min(self, o, dx, dy):
        n, e, s, w = o.wall_distances
        return min(n - dy, e - dx, s + dy, w + dx)
    def step(self, o):
        b, d, th = o.angle_to_ball, o.distance_to_ball, o.heading
        if self.side == 0 and d < 0.3:
            self.side = 1 if b >= 0 else -1
        side = self.side or (1 if b >= 0 else -1)
        # ball position relative to robot; robot position on the circle relative to ball
        bx, by = d * math.cos(th + b), d * math.sin(th + b)
        self.since_flip += 1
        if d < 0.15 and self.since_flip > 15:
            # the point of the orbit ahead: robot's angle around the ball, advanced by look
            phi = math.atan2(-by, -bx)
            ahead = phi + side * self.look
            px, py = bx + self.r0 * math.cos(ahead), by + self.r0 * math.sin(ahead)
            if self._wall_min(o, px, py) < self.clear:
                back = phi - side * self.look
                qx, qy = bx + self.r0 * math.cos(back), by + self.r0 * math.sin(back)
                if self._wall_min(o, qx, qy) >= self._wall_min(o, px, py):
                    self.side = side = -side; self.since_flip = 0
                    self.braking = self.brake_steps
        target = side * (math.pi / 2 - math.atan(self.k * max(d - self.r0, 0.0)))
        if d < self.brake: v = self.levels[0]
        elif d < 0.5: v = self.levels[2]
        else: v = self.levels[3]
        # In the orbit's frame (ball wanted on the left): the bearing wrapped so that a
        # change of side turns the ball behind the robot, never across its nose.
        bs = side * b
        if bs <= -math.pi / 6:
            bs += 2 * math.pi
        err = bs - side * target
        ws = v * math.sin(bs) / max(d, 0.03) + self.gain * err
        w = side * ws
        if self.braking > 0:
            # Stop before turning on the spot: a spin at speed slides off the circle.
            self.braking -= 1
            return 0.0, 0.0
        if abs(b) > self.spin or (d < 0.15 and abs(err) > self.spin_err):
            v = 0.0  # turn on the spot: the distance to the ball stays as it is
        # generic wall guard
        if o.distance_to_wall < 0.2 and abs(o.angle_from_wall) < math.pi / 2:
            w = math.copysign(self.limit, o.angle_from_wall if o.angle_from_wall else 1.0)
            v = self.levels[0]
        return v, max(-self.limit, min(self.limit, w))

def report(name, s):
    """Print a score with its behaviour figures and terms."""
    print(f"{name:30s} F {s.fitness:9.1f} contacts {s.wall_contacts:5d} "
          f"wall15 {100 * s.wall_share:5.1f}% dist {s.mean_distance:.3f} "
          f"near {100 * s.near_share:5.1f}% speed {100 * s.speed_share:5.1f}% "
          + ' '.join(f'{k[:6]} {v:.0f}' for k, v in s.breakdown.items()), flush=True)


if __name__ == '__main__':
    from fgnp_evolver.evaluation import episodes_for, EvaluationSettings, play_controller
    from fgnp_evolver.fitness import mean_score
    eps = episodes_for(424242, 2, 0, int(sys.argv[1]) if len(sys.argv) > 1 else 20, 1000)
    for kw in [ast.literal_eval(a) for a in sys.argv[2:]]:
        scores = play_controller(Shadow(**kw), eps, EvaluationSettings())
        report(str(kw), mean_score(scores))
        print('   worst', round(min(s.fitness for s in scores)), 'contact eps', sum(s.wall_contacts > 0 for s in scores))
