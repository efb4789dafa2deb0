# The learned arm whose approach stands still once it has arrived (issue 21):
# config/evolve_learned_narrow.yaml (arm (w)) with genome.stop_at_goal: [approach_field].
# Why: approach_field's episodes end where it arrives within 12 cm of the ball, so no training
# episode fires its rules there, and there it mostly drives straight on at S1 (the first
# action, greedy in the 68 of its 120 rules there that never learnt): from its own 800 starts
# played on past arrival it touches the ball in 799 of them. The GNP keeps it running there,
# and by a wall it pushes the ball into the wall and follows it: in (t) seed 4's first finalist, played frozen on 40 held-out episodes, 958
# wall-contact steps have approach_field acting, 910 of them within 12 cm of the ball. (w)'s
# stored finalists of seed 4's evolution 5, re-picked on their 200 pick episodes with it: five
# score 3,266 to 4,225 with no contact, against 1,533 (21 contact steps) to 3,484 as (w)
# played them, and the other five, which never run approach_field past arrival, the same. In
# its evolution 0 every finalist still touches walls (307 to 17,997 steps), programs evolved
# without it. Evolution plays it too, so every evolution here is new.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_stop_at_goal.yaml
# Every other value is config/evolve_learned_narrow.yaml's (extends), its node types too.
extends: evolve_learned_narrow.yaml
genome:
  stop_at_goal: [approach_field]   # within 12 cm of the ball it stops, not drives on
