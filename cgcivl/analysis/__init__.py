"""Analyses of trained runs: Section 3 value errors per pair class; value maps (Fig. 3, later)."""
