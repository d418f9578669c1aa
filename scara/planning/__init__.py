"""Planning: state spaces, validity and edge checks, metrics, neighbour rules, samplers, the PRM and the exact reference."""
