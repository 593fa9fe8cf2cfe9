"""The walkthrough (``physio tui``): its front end over the session engine, pictures, role-play."""
