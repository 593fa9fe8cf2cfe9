# yaml-language-server: $schema=../../schemas/sweep.schema.json
#
# A search over the belief-state Q-learner: its discount, step-size floor, exploration
# schedule and the width of the belief_capacity bins. Every candidate is trained with 3
# seeds (120M set-steps each, about a minute on one core) and scored by its mean episode
# reward on the paper's plan; the paper's Eq. 2 reward is recorded too.
#
#   physio sweep policies/sweeps/belief_q_sweep.yaml --out sweeps/belief_q_sweep
#
# Kill it at any point and run the same command again: it resumes. The best trial is
# written as sweeps/belief_q_sweep/best_policy.yaml; policies/belief_q.yaml ships it.
kind: sweep
name: belief_q_sweep
description: Belief-state Q-learning; discount, step-size floor, exploration and bin width.
base: ../belief_q.yaml
plan: ../../plans/paper_uniform_10.yaml
space:
  - path: algorithm.gamma                 # discount factor
    type: float
    low: 0.3
    high: 0.8
  - path: algorithm.min_learning_rate     # floor on the 1/visits step size
    type: float
    low: 0.004
    high: 0.04
    log: true
  - path: algorithm.epsilon.decay_fraction
    type: float
    low: 0.3
    high: 0.8
  - path: state.features[2].bin_pct       # belief_capacity bin width, % of goal
    type: categorical
    choices: [2.5, 5.0]
objective:
  measure: mean_episode_reward            # under the plan's reward (Eq. 2 here)
  direction: maximize
  episodes: 100                           # sessions per patient x pattern cell
  seed: 0
trials: 8
seeds: [0, 1, 2]
parallel: 2                               # trials proposed and run together
sampler: {kind: tpe, seed: 0, startup_trials: 4}
pruning:
  kind: median
  startup_trials: 2
  warmup_steps: 1                         # never prune on the quarter-length look alone
  fractions: [0.25]                       # a quarter-length first training: a cheap early look
