"""Off-policy evaluation: a candidate policy's value estimated from logged sessions.

``physio ope`` (see docs/ope.md): :mod:`.logs` reads the sessions, :mod:`.evaluate`
replays the candidate on them and runs the tabular estimators of :mod:`.estimators`
(per-decision weighted importance sampling, weighted doubly robust, fitted Q evaluation)
with bootstrap intervals; :mod:`.offline` learns a table from logged transitions.
"""
