# expect: 2:7: kind: unknown document kind ['plan'] (one of: plan, patient, pattern, reward, policy, exercise_catalogue, sweep, course, robot)
kind: [plan]
name: x
