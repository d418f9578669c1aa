"""The arm: kinematics with the Jacobian (paper eqs. (1)-(2)), dynamics (eqs. (3)-(7)) and their symbolic derivation."""
