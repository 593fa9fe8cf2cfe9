# yaml-language-server: $schema=../../../schemas/patient.schema.json
# The high performer of patients/high_performer.yaml with a range of motion (ROM) that falls with
# over-exertion: the model's assumed default decline (docs/model.md, "Range of motion"), so
# that a plan can measure ROM and a policy can learn from it. Everything else is the same.
#
# High performer - exertion tolerance group "high" from the paper's Table I (k-means
# clustering of 63 expert-roleplayed sessions). This patient tolerates extra repetitions well: over-exerted sessions reached 86.9% of the instructed reps at an average PE of 4.4.
#
# How perceived exertion (PE, Borg CR10 0-10) is simulated for every set, with
# d = instructed reps - baseline reps (what the patient could do today):
#   d = 0           -> PE = optimal (3.0, "moderate")
#   over by d reps  -> PE = over_1rep + (10 - over_1rep) * (d - 1) / 4, 10 from 5 reps on
#   under by d reps -> PE = under_1rep - under_1rep * (d - 1) / 4,     0 from 5 reps on
kind: patient
id: high_performer_rom
title: High performer
description: >-
  Exertion tolerance "high" (paper Table I). Under-exerted sessions: 106.3% of
  instructed reps achieved, average PE 1.3. Over-exerted sessions: 86.9% achieved,
  average PE 4.4.
tolerance: high
pe:
  under_1rep: 1.3        # Table I, "Under" average PE for this group
  over_1rep: 4.4         # Table I, "Over" average PE for this group
  saturation_reps: 5     # paper: beyond a 5-rep difference, the scale's extreme
  optimal: 3.0           # paper: PE is exactly 3.0 when instructed == baseline
# Random day-to-day wobble on each set's baseline reps (standard deviation, in reps).
# Default 0.5 (docs/model.md, "Baseline reps"); this is the setting that moves results
# most (PPO evaluated at 1.0 drops from 13.75 to 11.17 of 18). Reports always state it.
noise_sd: 0.5
# What this patient says when asked about exertion, per Borg CR10 band: the band's scores
# are the ones physio's one Borg table gives its words (physio_dsl/schema/borg.py), so the
# answer says what the robot's label says. Effort in effort words: pain is another question.
answers:
  - label: nothing at all
    answers:
      - "I didn't feel that at all."
      - "Nothing, my arm hardly did anything."
  - label: very, very light
    answers:
      - "That was hardly any effort."
      - "I barely noticed it."
  - label: very light
    answers:
      - "That was very easy."
      - "Easy, I could do that all day."
  - label: light
    answers:
      - "That felt quite easy."
      - "Fine, not much effort at all."
  - label: moderate
    answers:
      - "That felt fine."
      - "Okay, a bit of effort but comfortable."
  - label: somewhat hard
    answers:
      - "That was a little difficult."
      - "I felt that one, it was getting harder."
  - label: hard
    answers:
      - "That was hard, my arm is tired."
      - "That was hard work."
  - label: very hard
    answers:
      - "That was very hard, I struggled with the last ones."
      - "Very hard, my arm is really tired now."
  - label: maximal
    answers:
      - "I couldn't do any more, that was too much."
      - "That was everything I had, I had to stop."
# Assumed (docs/model.md): full 120 degrees up to PE 5, 6% of it lost per CR10 point
# above, measured with a 3-degree error.
rom: {}
