# The learned arm of the nodes that compose, mutated gently (issue 21): config/
# evolve_learned_core.yaml (arm (n)) with each connection rewired with probability 0.03 in
# place of the paper's 0.1 (about 1.5 of its 51 connections a mutant, not 5). Why: of 100
# mutants of arm (n) seed 0's best.json at 0.1, 63 % scored over 2,000 worse on 6 common
# episodes (median -5,776: most of the 77 mutants a generation undo a good program); at 0.03,
# 29 % (median 0). Arm (n) seed 1's search never found the composition its selection would
# have ranked first (89 % of 3-episode draws).
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_low_mutation.yaml
# Every other value is config/evolve_learned_core.yaml's (extends), its node types too.
extends: evolve_learned_core.yaml
mutation_probability: 0.03   # per connection gene (the paper's 0.1)
