"""The rates of the `riemann` scheme: impedance-weighted pair Riemann problems.

The design and its sources are in docs/scheme.md (and ../shared/notes/riemann-sph.md).
"""

from numba import njit


@njit(cache=True, nogil=True, error_model="numpy")
def riemann_pair_rates(
    x,
    u,
    p,
    grad,
    inv_rho,
    vol,
    cont,
    p_omega,
    impedance,
    layer,
    sound,
    alpha_u,
    beta,
    alpha_rho,
    pairs,
    drho,
    du,
    viscosity,
    mass_flux,
):
    """Rates D rho/Dt and Du/Dt of the `riemann` scheme (docs/scheme.md), pair by pair.

    An acoustic Riemann problem at each pair's midpoint (Parshikov & Medin 2002; Rezavand,
    Zhang & Hu 2020), with Z = rho0 c fixed per material and Z_s = Z_i + Z_j:
      u~_ij  = (Z_i u_i + Z_j u_j)/Z_s - chi_ij alpha_rho r_ij (p_i - p_j)/Z_s,
      D rho_i/Dt = (rho_i/Omega_i) sum_j V_j 2 (u_i - u~_ij) dW_ij(h_i)/dx_i,
      Pi_ij  = -alpha_u (Y_i Y_j/(Y_i + Y_j)) w_ij,  w_ij = (u_i - u_j) r_ij  (every pair),
      Y_k    = Z_k + rho_k (beta/2) max(0, -w_ij),
      m_i Du_i/Dt = -sum_j V_i V_j [(2/Z_s)(Z_j p_i g_i/Omega_i + Z_i p_j g'_j/Omega_j)
                                    + Pi_ij (g_i + g'_j)],
    g_i = dW_ij(h_i)/dx_i, g'_j = dW_ij(h_j)/dx_i, chi_ij = 1 across a layer boundary (the
    pressure-jump term, `mass_flux`), Pi only with `viscosity`. Inside one material
    (Z_i = Z_j, chi = 0) the non-dissipative part is eqs. (13) and (14). The pair force is
    antisymmetric (momentum to round-off); u~ is the same for i and j.
    Y is the acoustic Z of the note for sound and receding pairs; an approaching pair's grows
    by rho (beta/2)|w|, the quadratic term of eq. (22)'s signal speed (21) (beta = 4 is the
    scheme's default). Without it an impact at u = 3 c crosses particles within 30 steps:
    the acoustic Z is the right impedance of a weak wave only (docs/scheme.md).
    Per particle (from `compute_rates`): 2/(h^3 sqrt(pi)), 1/rho, V = m/rho, rho/Omega and
    p/Omega; the kernel gradients of a pair as in `pair_rates` (for i < j: r_ij = -1).
    """
    pair_start, pair_j, _, _, ei, ej, _ = pairs
    n = x.size
    for i in range(n):
        drho[i] = 0.0
        du[i] = 0.0
    for i in range(n):
        drho_i = 0.0
        du_i = 0.0
        z_i = impedance[i]
        for k in range(pair_start[i], pair_start[i + 1]):
            j = pair_j[k]
            r = x[j] - x[i]
            dwi = r * grad[i] * ei[k]  # g_i
            dwj = r * grad[j] * ej[k]  # g'_j
            z_j = impedance[j]
            inv_zs = 1.0 / (z_i + z_j)
            u_star = (z_i * u[i] + z_j * u[j]) * inv_zs
            if len(mass_flux):
                if layer[i] != layer[j]:
                    u_star += alpha_rho * (p[i] - p[j]) * inv_zs  # r_ij = -1
            drho_i += cont[i] * vol[j] * 2.0 * (u[i] - u_star) * dwi
            drho[j] -= cont[j] * vol[i] * 2.0 * (u[j] - u_star) * dwj
            f = 2.0 * inv_zs * (z_j * p_omega[i] * dwi + z_i * p_omega[j] * dwj)
            if len(viscosity):
                w = u[j] - u[i]  # w_ij = (u_i - u_j) r_ij, r_ij = -1
                # the impedances of an approaching pair, grown for a strong shock
                grow = 0.5 * beta * max(0.0, -w)
                zs_i = z_i + grow / inv_rho[i]
                zs_j = z_j + grow / inv_rho[j]
                f -= alpha_u * zs_i * zs_j / (zs_i + zs_j) * w * (dwi + dwj)
            du_i -= vol[j] * inv_rho[i] * f
            du[j] += vol[i] * inv_rho[j] * f
        drho[i] += drho_i
        du[i] += du_i
