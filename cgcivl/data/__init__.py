"""Datasets in OGBench's format: generation per family, validation, loading."""
