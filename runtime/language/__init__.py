"""The robust command language of seed 003 (section 6)."""
