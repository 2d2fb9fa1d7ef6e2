"""Thermodynamics: every equation of state (the paper's and p(rho, e)), a material library.

Layer 0 (imports nothing of the package but `numba_cache`). SI units throughout, but for
the paper's non-dimensional barotropic law: rho in kg/m^3, e (specific internal energy) in
J/kg, p in Pa, c in m/s.

* `eos` - every equation of state: the paper's barotropic law p = (rho - rho0)/Ca
  (non-dimensional; NumPy functions, and `barotropic_pressure` for the compiled loops),
  and ideal gas, stiffened gas, Mie-Grueneisen on a linear Us = C0 + s up Hugoniot and
  Tillotson, as small Numba functions of (rho, e) that take floats or arrays alike.
* `materials` - the named materials of `materials.yaml`, each number with its source;
  quantities may carry units (pint), converted to SI on loading.
"""
