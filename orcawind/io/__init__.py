"""Readers and writers: OpenFAST decks, the libfast turbine model, MCAP recordings."""
