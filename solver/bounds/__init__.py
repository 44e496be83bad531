"""Value bounds: initial bounds, the alpha-vector lower bound, sawtooth and grid upper bounds."""
