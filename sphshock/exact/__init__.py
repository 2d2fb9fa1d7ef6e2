"""Exact solutions: the two-material Riemann problem, chained plateaus, a Godunov reference.

Physics. Each material k has the EoS
``p = (rho - rho0_k)/Ca_k`` with the constant sound speed ``c_k = Ca_k**-1/2``.

* **Shocks** follow from the Rankine-Hugoniot conditions ``[rho (u - S)] = 0`` and
  ``[rho u (u - S) + p] = 0``. With ``p_b - p_a = c^2 (rho_b - rho_a)`` they give the mass
  flux through the shock ``|rho (u - S)| = c sqrt(rho_a rho_b)`` and the velocity jump
  ``|u_b - u_a| = c (rho_b - rho_a)/sqrt(rho_a rho_b)``.
* **Rarefactions** keep the Riemann invariants ``u +- c ln(rho)`` (c constant per material);
  inside a fan ``u -+ c = (x - x0)/t``.
* The star pressure p* solves ``g(p) = f_L(p) + f_R(p) + u_R - u_L = 0`` (Toro's structure),
  with ``f_K(p) = c_K (rho - rho_K)/sqrt(rho rho_K)`` for ``p > p_K`` (shock) and
  ``f_K(p) = c_K ln(rho/rho_K)`` for ``p <= p_K`` (rarefaction), ``rho = rho_K + Ca_K (p - p_K)``.
  g is increasing and concave (f_K is C^2 across p = p_K), so Newton's method from below
  converges monotonically; a bracket makes it safe from above.
* **Tension** is allowed down to ``p = -rho0/Ca`` (rho = 0). Because the invariants are
  logarithmic, rho* > 0 exists for any finite velocity difference, but it falls like
  ``exp(-du/(c_L + c_R))``: a receding pair at a few sound speeds stretches the material to
  a tiny fraction of rho0, where the linear EoS with unlimited tension has no meaning and rho
  computed from p loses all digits. Below ``min_density_fraction`` (default 1e-6) of rho0 on
  either side the problem is treated as cavitation and `CavitationError` is raised.

Three solutions of a layered scene, from the most exact to the most general:

1. `riemann` - one Riemann problem between two materials, or a material and vacuum.
2. `wave_pattern` - the chain of Riemann problems of a layered scene: the impact, each
   wave meeting an interface, a free surface or another shock. Exact (to round-off) until
   the first time a rarefaction fan meets anything (`WavePattern.valid_until`).
3. `reference_profile` - a Lagrangian Godunov finite-volume scheme (Numba; exact two-material
   Riemann solver at every face, p = 0 at free ends, gaps close when their faces meet) for
   any time, with a self-convergence estimate from a run at half the resolution.

`exact_solution(scene, t)` picks the chained solution when ``t <= valid_until`` and the
reference otherwise, and says which. `exact_dataset` and `plateau_table` present it.
"""
