"""Data shipped with coolkit: rate sets (``rates/``) and default tables (``tables/``)."""
