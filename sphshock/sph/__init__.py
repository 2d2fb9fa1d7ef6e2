"""The SPH scheme, independent of any study: Numba kernels, the effects plan, the time loop
with its stability guard, a run's dataset, and the all-pairs NumPy reference."""
