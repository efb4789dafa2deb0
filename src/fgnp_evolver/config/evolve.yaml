# The base config: every shipped config and every --config file starts from these values
# (`make evolve-orbit` runs them as they are; they were the main job before arm (x),
# config/evolve_learned_stop_at_goal.yaml, `make evolve`). Algorithm 2 with the paper's
# settings on the orbit variant's node set, the paper's six node types plus `orbit` (the
# shadowing behaviour of arm (d) as a pre-built processing node, fgnp_controller.shadowing:
# approach at S4 and S3, brake to S1 within 0.4 m, circle the ball at 8.5 cm, turn back where
# the circle would meet a wall, turn away from a wall within 0.2 m ahead) and `ball_distance`
# (near, middle, far). Not the paper's exact node set: with the paper's six alone no evolved
# controller keeps off the walls (the pursuit node touches the ball, which then sticks to the
# robot's face and is pushed into a wall); that set is config/evolve_paper.yaml (`make
# evolve-paper`), GNP with pre-trained Fuzzy-RL behaviours config/evolve_learned.yaml.
# --config names another file (a partial one: its values over these, its genome.instances
# in place of these); command-line options override single values.
seed: 0                      # the run seed: every random draw of the run derives from it
generations: 50              # at least 50 in the paper
population: 200              # 3 elites + 77 mutants + 120 crossover children
episodes: 3                  # episodes per individual per generation (common to all)
steps: 1000                  # control steps per episode (1/60 s each)

selection:
  tournament_size: 5
mutation_probability: 0.1    # per connection gene
crossover_probability: 0.5   # per node

hill_climbing:
  top: 3                     # elites it improves
  every: 10                  # generations between two rounds
  stagnation: 5              # also after this many generations without a better best
  budget: 24                 # evaluations per elite per round

genome:                      # random initial individuals: instances per node type
  instances:
    ball_angle: 4
    nearest_wall: 4
    avoid_north: 2
    avoid_east: 2
    avoid_south: 2
    avoid_west: 2
    speed: 4
    fuzzy_rl: 4
    ball_distance: 2         # the orbit variant's two node types
    orbit: 4
  time_range: [1, 5]         # execution times of processing nodes, control steps
  fuzzy_rl_model: pursuit_default
  steering_gain: 10.0        # 1/s

fitness:                     # Algorithm 1, in the paper's units
  speed_levels: [0.5, 1.0, 1.5, 2.0]        # S1..S4, m/s
  ball_distances_cm: [10, 20, 50]           # Db1..Db3, cm
  wall_distances_cm: [20, 15]               # Dw1, Dw2, cm
  adjustments: [20, 6, 50, 15, 500, 10]     # Fa1..Fa6
  pursuit_every_step: false  # true: the pursuit reward counts at every step
  moving_away_tolerance_cm: 0.01  # "moves away": the distance grew by more than this (cm)

validation:                  # picks best.json: fixed episodes of their own seed streams
  top: 10                    # every generation, the top 10 by training fitness play them;
  episodes: 10               # no wall contact there first, then the best validation mean
  finalists: 5               # the run's 5 best by that order, kept for the final pick:
  pick_episodes: 200         # after the last generation they play 200 more; best.json is
                             # the one with no wall contact there, then the best mean

test:                        # after the run: best.json and the top elites, held-out episodes
  elites: 5
  episodes: 10
  learn: true                # the controller's test mode: epsilon-greedy, online learning
  epsilon: 0.05

backend: local               # local | ros | cluster
workers: 0                   # local processes; 0: one per core
ros:
  workers: 2                 # worker pairs to spawn with --spawn-workers, or to look for
  episode_timeout: 60.0      # s without the episode's last state: re-run it
  max_reruns: 5              # per episode, before the run fails
cluster:
  address: ''                # Dask scheduler, e.g. tcp://10.0.0.5:8786; empty: local cluster
  workers: 2                 # workers of the local cluster
