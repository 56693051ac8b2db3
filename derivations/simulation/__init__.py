"""Time-domain simulation of configurations: the independent route to the responses."""
