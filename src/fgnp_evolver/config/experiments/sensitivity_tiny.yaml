# A tiny sensitivity run for the tests: a world variant, a test-mode variant, the fixed
# controllers, few steps.
name: sensitivity_tiny
episodes: {seed: 3, count: 2, steps: 60, learn: true, epsilon: 0.05}
controllers:
  example: {kind: example}
  fuzzy_rl_only: {kind: fuzzy_rl_only}
  rules: {kind: rules}
variants:
  default: {}
  grip_30: {max_acceleration: 30.0}
  no_exploration: {epsilon: 0.0}
  pursuit_frozen: {frozen_types: [fuzzy_rl]}   # the one learned type: as frozen
  frozen: {learn: false}
