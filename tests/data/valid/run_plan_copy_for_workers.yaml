# yaml-language-server: $schema=../../../schemas/plan.schema.json
# A small plan for the physio run tests: two patients, two patterns, a tiny learned policy.
kind: plan
name: run_test_copy
ability: 5
phases: [active, resistive]
blocks: [abduction, flexion, rotation]
sets_per_block: 3
goal_reps: {abduction: 8, flexion: 8, rotation: 6}
evaluate:
  patients: [../../../patients/low_performer.yaml, ../../../patients/high_performer.yaml]
  patterns: [../../../patients/patterns/struggling_day.yaml, ../../../patients/patterns/linear.yaml]
  policies: [fixed, heuristic, oracle, tiny_q.yaml]
  episodes: 6
  seed: 3
