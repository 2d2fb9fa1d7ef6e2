"""Measures of runs and summaries: plateau errors against the exact solution, which
measures a summary holds, convergence fits and Pareto fronts."""
