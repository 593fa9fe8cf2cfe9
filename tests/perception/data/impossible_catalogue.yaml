# yaml-language-server: $schema=../../../schemas/exercise_catalogue.schema.json
# A catalogue no repetition can pass (a 900-degree range of motion), for failing tests.
kind: exercise_catalogue
id: impossible
exercises:
  abduction:
    sensor: upper_arm
    peaks:
      min_prominence: 900
  flexion:
    sensor: upper_arm
    peaks:
      min_prominence: 900
  rotation:
    sensor: wrist
    peaks:
      min_prominence: 900
