"""What the API and the CLI run, with no FastAPI in them: running analyses and simulations within limits, study jobs."""
