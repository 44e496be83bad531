"""Value bounds: initial bounds, the alpha-vector lower bound, the sawtooth and grid upper bounds."""
