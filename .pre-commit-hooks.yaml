# physio's pre-commit hook (https://pre-commit.com). In a plan repository's
# .pre-commit-config.yaml (physio init writes one):
#
#   repos:
#     - repo: <where physio comes from>
#       rev: <a tag or commit>
#       hooks:
#         - id: physio-validate
#
# It runs `physio validate` on every staged YAML file that is a physio document (a physio
# `kind:` at the top level); other YAML files (pre-commit's own config, CI workflows) are left
# alone. Each problem is one FILE:LINE:COL: FIELD: MESSAGE line, and the commit stops.
- id: physio-validate
  name: physio validate
  description: Check physio plans, patient profiles, daily patterns, rewards and policy configs.
  entry: python -m physio_dsl.cli.hook
  language: python
  types_or: [yaml]
  require_serial: true
