"""FGNP's GNP controller: genome, interpreter, processing nodes and the Fuzzy-RL node."""
