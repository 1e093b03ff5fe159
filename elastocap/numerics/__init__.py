"""Numerics that know no physics, each idea once (the floor every other package imports from, never the reverse):

  roots       the zero of a function on a bracket; real roots of many polynomials at once
  bisection   a threshold bracketed in ln E
  chebyshev   Chebyshev-Gauss-Lobatto nodes, interpolation and integration matrices
  triangles   which triangles of a planar mesh hold which points
  linalg      sparsity patterns and the sparse and bordered-banded LU of Newton matrices
  ivp         the contract of a DAE solver and of its dense output, events, and the one loop that drives a solver
  bdf         the variable-order BDF integrator of implicit DAEs in conservation form (an ivp solver)
"""
