# Checks every plan, patient profile and daily pattern on each push and pull request.
name: validate
on: [push, pull_request]
jobs:
  validate:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Install physio
        run: pip install "physio-dsl @ git+{{HOOK_REPO}}@{{HOOK_REV}}"
      - name: Validate every plan, patient and pattern (a warning fails too)
        run: physio validate --strict plans patients
      - name: The schemas/ copy matches this physio (else run physio schema --out schemas)
        run: physio schema --check --out schemas
      - name: Compile every plan and its policies (no simulation)
        run: physio run plans/*.yaml --check
      - name: Show every plan, set by set
        run: |
          status=0
          for plan in plans/*.yaml; do physio show "$plan" || status=1; done
          exit $status
