# FGNP: `make evolve` runs the main job, `make test` the tests. Each sets the machine up
# (scripts/setup.sh: .venv with pinned ROS 2 Jazzy wheels, or the sourced ROS install) and
# builds the colcon workspace first; both steps are quick when nothing changed.
SHELL := /bin/bash
ENV := source scripts/env.sh
COLCON_BUILD := colcon build $$FGNP_COLCON_ARGS --symlink-install --event-handlers console_direct- \
	--cmake-args -DPython3_EXECUTABLE=$(CURDIR)/.venv/bin/python -DBUILD_TESTING=ON

.PHONY: all setup build evolve evolve-orbit evolve-paper evolve-learned evolve-learned-steady \
	evolve-learned-field evolve-learned-judged evolve-learned-resampled evolve-learned-stop \
	evolve-learned-wait evolve-learned-standoff evolve-learned-core evolve-learned-low-mutation \
	evolve-learned-one-step evolve-learned-repeat evolve-learned-restarts \
	evolve-learned-restarts-repeat evolve-learned-wait-repeat evolve-orbit-restarts \
	evolve-learned-validated-test evolve-learned-narrow evolve-learned-stop-at-goal models \
	sensitivity exploration exploration-by-node stop-at-goal long-test experiment test docs \
	fuzz soak bench lint lock clean

all: build

setup:
	@bash scripts/setup.sh

build: setup
	@$(ENV) && $(COLCON_BUILD) 2>&1 | grep -v "doesn't contain any 'local_setup" ; \
		exit $${PIPESTATUS[0]}

# The main job: arm (x), GNP of pre-trained Fuzzy-RL behaviours (approach_field, hold_ball,
# escape_wall and the paper's fuzzy_rl, judged by ball and wall distance; no hand-written
# behaviour node), an evolution with the paper's settings, evolved again (at most 8 times)
# until its final pick meets the bar (config/evolve_learned_stop_at_goal.yaml of fgnp_evolver,
# the evolver's default). Extra options: make evolve ARGS="--generations 10 --restarts 1"
evolve: build
	@$(ENV) && ros2 run fgnp_evolver evolve $(ARGS)

# The orbit variant, the main job before arm (x): the paper's six node types plus a pre-built
# orbit node and a ball-distance judgement (config/evolve.yaml).
evolve-orbit: build
	@$(ENV) && ros2 run fgnp_evolver evolve --config src/fgnp_evolver/config/evolve.yaml $(ARGS)

# The other node sets, one config each (make evolve-X runs config/evolve_X.yaml):
#   evolve-paper              the paper's exact node set
#   evolve-learned            arm (f): GNP with pre-trained Fuzzy-RL behaviour nodes and no
#                             hand-written behaviour node
#   evolve-learned-steady     arm (g): (f) less shadow_ball, ranked by the mean less half the
#                             episodes' standard deviation
#   evolve-learned-field      arm (h): (g) with approach_field, an approach that sees the walls
#   evolve-learned-judged     arm (i): (h) with twice its judgements of distance and half the
#                             paper's instances
#   evolve-learned-resampled  arm (j): (i) with its top 10 played on 10 more episodes every
#                             generation
#   evolve-learned-stop       arm (k): (j) with genome.idle: stop (a step in which no node gives
#                             a command stops the robot)
#   evolve-learned-wait       arm (l): (k) with genome.idle_wait: 30 (a standstill lasts at
#                             most 30 steps in a row, then the kept command drives again)
#   evolve-learned-standoff   arm (m): (l) with stand_off, a learned hold of a ball by a wall,
#                             and ball_wall_distance, the judgement that chooses it
#   evolve-learned-core       arm (n): (l) with only the learned nodes, fuzzy_rl and the two
#                             judgements a hand-wired GNP meets the bar with
#   evolve-learned-low-mutation  arm (o): (n) with each connection rewired with probability
#                             0.03, not the paper's 0.1
#   evolve-learned-one-step   arm (p): (n) with every processing node acting for 1 control
#                             step, not 1 to 5
#   evolve-learned-repeat     arm (q): (p) with genome.idle: repeat (a judgement-only cycle
#                             runs the last processing node again, not its command blind)
#   evolve-learned-restarts   arm (r): (n) evolved again, at most 4 times, until the final
#                             pick meets the bar on its pick episodes
#   evolve-learned-restarts-repeat  arm (s): (r) with genome.idle: repeat
#   evolve-learned-wait-repeat  arm (t): (r) with genome.idle_after_wait: repeat (a pause of
#                             30 steps, then the last processing node acts again)
#   evolve-orbit-restarts     arm (u): the orbit variant evolved again, at most 4
#                             times, until the final pick meets the bar on its pick episodes
#   evolve-learned-validated-test  arm (v): (t) with validation.mode: test (the finalists
#                             ordered by how they do in the test mode)
#   evolve-learned-narrow     arm (w): (t) with hold_ball exploring among its 2 best actions,
#                             evolved again at most 8 times
#   evolve-learned-stop-at-goal  arm (x): (w) with approach_field standing still once it has
#                             arrived within 12 cm of the ball
NODE_SETS := evolve-paper evolve-learned evolve-learned-steady evolve-learned-field \
	evolve-learned-judged evolve-learned-resampled evolve-learned-stop evolve-learned-wait \
	evolve-learned-standoff evolve-learned-core evolve-learned-low-mutation \
	evolve-learned-one-step evolve-learned-repeat evolve-learned-restarts \
	evolve-learned-restarts-repeat evolve-learned-wait-repeat evolve-orbit-restarts \
	evolve-learned-validated-test evolve-learned-narrow evolve-learned-stop-at-goal

$(NODE_SETS): evolve-%: build
	@$(ENV) && ros2 run fgnp_evolver evolve \
		--config src/fgnp_evolver/config/evolve_$(subst -,_,$*).yaml $(ARGS)

# Re-train the shipped Fuzzy-RL models (fgnp_controller/models) by their recipes, seed 0
# (shadow_ball, approach_field and stand_off last: they start from hold_ball's,
# approach_ball's and shadow_ball's), and hold_ball_narrow (arm (w)'s: 2 candidates).
models: build
	@$(ENV) && for behaviour in pursuit approach_ball hold_ball escape_wall shadow_ball \
			approach_field stand_off; do \
		ros2 run fgnp_controller train_behaviour --behaviour $$behaviour --seed 0 \
			-o src/fgnp_controller/models/$${behaviour}_default.json || exit 1; done && \
		ros2 run fgnp_controller train_behaviour --behaviour hold_ball --candidates 2 \
			--seed 0 -o src/fgnp_controller/models/hold_ball_narrow.json

# The claims against the world: fixed controllers across world variants
# (config/experiments/sensitivity.yaml) into results/sensitivity.
sensitivity: build
	@$(ENV) && ros2 run fgnp_evolver sensitivity \
		--config src/fgnp_evolver/config/experiments/sensitivity.yaml $(ARGS)

# Where the held-out test's rare wall contacts come from: the orbit variant's and arms (k), (l)
# and (n)'s runs on the held-out episodes with and without exploration, into results/exploration.
exploration: build
	@$(ENV) && ros2 run fgnp_evolver sensitivity \
		--config src/fgnp_evolver/config/experiments/exploration.yaml $(ARGS)

# What each learned node type's exploration costs arms (r) and (t) on the held-out episodes,
# one type at a time greedy and frozen, into results/exploration_by_node.
exploration-by-node: build
	@$(ENV) && ros2 run fgnp_evolver sensitivity \
		--config src/fgnp_evolver/config/experiments/exploration_by_node.yaml $(ARGS)

# What approach_field does past its goal: arms (r) and (t) on the same 100 held-out episodes
# with it standing still once it has arrived (genome key stop_at_goal), and as they run ->
# results/stop_at_goal (config/experiments/stop_at_goal.yaml).
stop-at-goal: build
	@$(ENV) && ros2 run fgnp_evolver sensitivity \
		--config src/fgnp_evolver/config/experiments/stop_at_goal.yaml $(ARGS)

# How often the runs at the bar touch a wall: 1,000 further episodes each, into
# results/long_test.
long-test: build
	@$(ENV) && ros2 run fgnp_evolver sensitivity \
		--config src/fgnp_evolver/config/experiments/long_test.yaml $(ARGS)

# The committed results: every arm and seed of config/experiments/paper.yaml into
# results/paper (resumable: run it again after an interruption).
# The documentation site from docs/ (MyST Markdown) and the docstrings: build/docs/html.
DOCS_OUT ?= build/docs/html
docs: build
	@$(ENV) && sphinx-build -q -b html docs $(DOCS_OUT) && echo "docs: $(DOCS_OUT)/index.html"

experiment: build
	@$(ENV) && ros2 run fgnp_evolver experiment \
		--config src/fgnp_evolver/config/experiments/paper.yaml $(ARGS)

test: build
	@bash scripts/test.sh

# The dedicated fuzz run: 10,000 or more generated cases per target (make test runs a sample);
# it prints how many cases each target tried. ARGS="-k huge" picks targets.
fuzz: build
	@$(ENV) && FGNP_FUZZ=full ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST \
		python -m pytest tests/test_fuzz.py tests/test_fuzz_inputs.py -p no:cacheprovider -q --timeout 0 \
		--hypothesis-show-statistics --durations 0 $(ARGS)

# Four worker pairs playing episodes for ten minutes: losses, failed calls, memory.
soak: build
	@$(ENV) && ros2 run fgnp_evolver soak --pairs 4 --minutes 10 $(ARGS)

bench: build
	@$(ENV) && ros2 run fgnp_evolver bench $(ARGS)

lint: build
	@$(ENV) && colcon test --packages-select-regex fgnp_ --pytest-args -m linter \
		&& colcon test-result

# Re-pin requirements.txt from requirements.in in a scratch venv.
lock:
	@rm -rf .lock-venv && python3 -m venv .lock-venv \
		&& .lock-venv/bin/pip install -q --upgrade pip \
		&& .lock-venv/bin/pip install -q -r requirements.in \
		&& .lock-venv/bin/pip inspect | python3 scripts/lock.py > requirements.txt \
		&& rm -rf .lock-venv && echo "requirements.txt re-pinned"

clean:
	rm -rf build install log
