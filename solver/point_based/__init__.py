"""Point-based value iteration over a fixed belief set: PBVI and Perseus."""
