"""The command-line entry points of fgnp_evolver, each a thin `main`."""
