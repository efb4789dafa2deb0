"""FGNP's evolver: Algorithm 1 fitness, Algorithm 2 evolution and evaluation backends."""
