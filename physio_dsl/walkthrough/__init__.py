"""A session walkthrough one set at a time: the runner, its view records, role-play, media."""
