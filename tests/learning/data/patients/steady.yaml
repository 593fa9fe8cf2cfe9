# yaml-language-server: $schema=../../../../schemas/patient.schema.json
# An average performer without day-to-day noise (known-answer tests).
kind: patient
id: steady
tolerance: average
pe: {under_1rep: 1.8, over_1rep: 5.5, saturation_reps: 5, optimal: 3.0}
noise_sd: 0.0
