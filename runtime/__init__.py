"""The robot executive: belief filter, policy query and sequencer (work in progress)."""
