"""Reports rendered from Parquet only: Table 1 (and, later, the figures)."""
