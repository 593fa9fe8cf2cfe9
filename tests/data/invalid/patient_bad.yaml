# expect: 5:12: tolerance: must be one of 'low', 'average' or 'high', got 'medium'
# yaml-language-server: $schema=../../../schemas/patient.schema.json
kind: patient
id: somebody
tolerance: medium
pe: {under_1rep: 1.8, over_1rep: 5.5}
