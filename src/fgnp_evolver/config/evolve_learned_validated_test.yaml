# The learned arm whose finalists are ordered by how they do in the test mode (issue 21):
# config/evolve_learned_wait_repeat.yaml (arm (t)) with validation.mode: test. Every
# generation its top 10 play the 10 validation episodes in the controller's test mode
# (epsilon-greedy, learning online), as the pick and held-out episodes are played, where (t)
# plays them frozen and greedy; training, ranking and breeding stay frozen and greedy. Why:
# (t)'s picks that miss the bar miss it in the test mode: seed 4's four picks scored 4,933
# (803 contact steps), 1,320 (395), 2,444 and 2,494 on their pick episodes, each from
# finalists that validation, played greedily, had put first; on the long test's 1,000
# episodes (t)'s seeds 1 to 3 score 4,682 to 5,040 greedy and 3,764 to 3,922 in the test mode.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_validated_test.yaml
# Every other value is config/evolve_learned_wait_repeat.yaml's (extends), its node types too.
extends: evolve_learned_wait_repeat.yaml
validation:
  mode: test                 # the top play the validation episodes in the test mode
