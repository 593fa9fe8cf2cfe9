# yaml-language-server: $schema=../../schemas/sweep.schema.json
#
# A search over the paper-state Q-learner's settings, its state's running-average window
# and the weight of the reward's reps term: which learner and reward give the best robot
# on the paper's plan? Every candidate is trained with 3 seeds and scored by its mean
# episode reward on the plan (the paper's Eq. 2 reward is recorded for every candidate
# too, whatever reward it was trained on).
#
#   physio sweep policies/sweeps/paper_q_sweep.yaml --out sweeps/paper_q_sweep
#
# Kill it at any point and run the same command again: it resumes.
kind: sweep
name: paper_q_sweep
description: Paper-state Q-learning; learner settings, history window and reward weight.
base: ../paper_q.yaml
plan: ../../plans/paper_uniform_10.yaml
space:
  - path: algorithm.gamma                 # discount factor
    type: float
    low: 0.3
    high: 0.99
  - path: algorithm.min_learning_rate     # floor on the 1/visits step size
    type: float
    low: 0.01
    high: 0.3
    log: true
  - path: algorithm.epsilon.decay_fraction
    type: float
    low: 0.2
    high: 0.9
  - path: state.features[2].window        # avg_reps: sets averaged (the paper: 2)
    type: int
    low: 1
    high: 3
  - path: reward.terms[0].weight          # the reps term's weight while training (paper 0.8)
    type: categorical
    choices: [0.6, 0.7, 0.8, 0.9]
objective:
  measure: mean_episode_reward            # under the plan's reward (Eq. 2 here)
  direction: maximize
  episodes: 100                           # sessions per patient x pattern cell
  seed: 0
trials: 30
seeds: [0, 1, 2]
parallel: 2                               # trials proposed and run together
sampler: {kind: tpe, seed: 0, startup_trials: 8}
pruning:
  kind: median
  startup_trials: 6
  warmup_steps: 1                         # never prune on the quarter-length look alone
  fractions: [0.25]                       # a quarter-length first training: a cheap early look
