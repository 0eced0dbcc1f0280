"""Passes: plain functions from IR to IR (bind, scrub, ground, ...), one module each."""
