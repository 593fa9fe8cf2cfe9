# pre-commit (https://pre-commit.com) runs physio's check before every commit:
#   pip install pre-commit && pre-commit install
# Every YAML file with a `kind:` (plans, patients, patterns) is validated; a problem stops
# the commit and is printed as FILE:LINE:COL: FIELD: MESSAGE. `--strict` stops it for a
# warning too (FILE:LINE:COL: warning: FIELD: MESSAGE): a limit that would not do what you
# meant, such as a percentage that rounds down to no rep.
# `repo` is where your physio comes from and `rev` its version (a tag or commit).
repos:
  - repo: {{HOOK_REPO}}
    rev: {{HOOK_REV}}
    hooks:
      - id: physio-validate
        args: [--strict]
