"""The rates of the paper's scheme: eqs. (13), (14), (22), (23) and their variants.

The dissipative density term comes in three forms (effects.mass_flux_form): the paper's
(23), (23) with the density relaxed to the particle spacing (`volume`, the relaxation in
`spacing`), and delta-SPH.
"""

from numba import njit


@njit(cache=True, nogil=True, error_model="numpy")
def pressure_gradient(x, p, vol, pairs, grad, grad_p, renorm):
    """Renormalised SPH gradient of p (Antuono et al. 2010), for delta-SPH:
    grad p_i = sum_j (p_j - p_i) dW_ij/dx_i V_j / sum_j (x_j - x_i) dW_ij/dx_i V_j,
    exact for linear p, also next to a free end (one-sided neighbours)."""
    pair_start, pair_j, ei, ej = pairs.start, pairs.j, pairs.ei, pairs.ej
    for i in range(x.size):
        grad_p[i] = 0.0
        renorm[i] = 0.0
    for i in range(x.size):
        for k in range(pair_start[i], pair_start[i + 1]):
            j = pair_j[k]
            r = x[j] - x[i]
            dwi = r * grad[i] * ei[k]
            dwj = r * grad[j] * ej[k]
            dp = p[j] - p[i]
            grad_p[i] += dp * dwi * vol[j]
            grad_p[j] += dp * dwj * vol[i]
            renorm[i] += r * dwi * vol[j]
            renorm[j] += r * dwj * vol[i]
    for i in range(x.size):
        grad_p[i] = grad_p[i] / renorm[i] if renorm[i] > 0.0 else 0.0


@njit(cache=True, nogil=True, error_model="numpy")
def pair_rates(x, stage, fixed, work, pairs, par, sw):
    """Rates D rho/Dt and Du/Dt: eqs. (13), (14), (22) and (23), pair by pair.

    Per particle (`work`, from `step.rates`): grad = 2/(h^3 sqrt(pi)), inv_rho = 1/rho,
    vol = m/rho, cont = rho/Omega, p_omega = p/Omega. Every pair term is added to i and
    subtracted (with the mass of the other particle) from j, so total momentum
    is conserved to round-off. For a pair i < j (x_i < x_j): r = x_j - x_i > 0,
    r_ij = sign(x_i - x_j) = -1 and dW_ij(h)/dx_i = 2 r / h^2 W(r, h).
    The terms of i are summed in registers over its pairs (j > i) and added once: the
    rates of i are complete then, since its pairs with j < i came before.

    The dissipative density term: `mass_flux` the paper's (23) (also the `volume` form,
    which `step.rates` follows with `spacing.relax_to_spacing`), or `delta_diffusion` the
    delta-SPH term in pressure form (see below).
    """
    pair_start, pair_j, ei, ej = pairs.start, pairs.j, pairs.ei, pairs.ej
    u, rho, h, sound, drho, du = stage.u, stage.rho, stage.h, stage.sound, stage.drho, stage.du
    mass, inv_ca = fixed.mass, fixed.inv_ca
    p, grad, inv_rho, vol, cont, p_omega = (
        work.p, work.grad, work.inv_rho, work.vol, work.cont, work.p_omega
    )  # fmt: skip
    alpha_u, beta, alpha_rho = par.alpha_u, par.beta, par.alpha_rho
    viscosity, mass_flux, delta_diffusion = sw.viscosity, sw.mass_flux, sw.delta_diffusion
    for i in range(x.size):
        drho[i] = 0.0
        du[i] = 0.0
    if len(delta_diffusion):
        pressure_gradient(x, p, vol, pairs, grad, work.grad_p, work.renorm)
    grad_p = work.grad_p
    for i in range(x.size):
        drho_i = 0.0
        du_i = 0.0
        for k in range(pair_start[i], pair_start[i + 1]):
            j = pair_j[k]
            r = x[j] - x[i]
            dwi = r * grad[i] * ei[k]  # dW_ij(h_i)/dx_i
            dwj = r * grad[j] * ej[k]  # dW_ij(h_j)/dx_i
            du_ij = u[i] - u[j]
            # (13): continuity with the Omega correction
            drho_i += cont[i] * vol[j] * du_ij * dwi
            drho_j = cont[j] * vol[i] * du_ij * dwj
            # (14): momentum, symmetric in the two smoothing lengths
            f = (p_omega[i] * dwi + p_omega[j] * dwj) * inv_rho[i] * inv_rho[j]
            du_i -= mass[j] * f
            du_j = mass[i] * f
            if len(viscosity) or len(mass_flux):
                # r_ij * mean dW/dx_i, eq. (21): negative for every pair
                rdw = -0.5 * (dwi + dwj)
                w = -du_ij  # w_ij = (u_i - u_j) r_ij
                vsig = 0.5 * (sound[i] + sound[j] - beta * min(0.0, w))
                if len(viscosity):
                    # (22): only approaching pairs (w_ij < 0), Monaghan (1997)
                    if w < 0.0:
                        q = alpha_u * vsig * 2.0 / (rho[i] + rho[j]) * du_ij * rdw
                        du_i += mass[j] * q
                        du_j -= mass[i] * q
                if len(mass_flux):
                    # (23), final form: a flux driven by the pressure difference
                    g = alpha_rho * (p[i] - p[j]) / vsig * rdw
                    drho_i += vol[j] * g
                    drho_j -= vol[i] * g
            if len(delta_diffusion):
                # delta-SPH (Molteni & Colagrossi 2009, Antuono et al. 2010) diffusing p,
                # not rho: delta h c sum_j psi_ij dW_ij/dx_i V_j with
                # psi_ij = 2 [(p_j - p_i) - (grad p_i + grad p_j)/2 (x_j - x_i)] / (x_j - x_i),
                # turned into a density rate by drho = Ca dp. Zero where p is linear in x,
                # so a density jump at equal pressure stays put.
                jump = p[j] - p[i] - 0.5 * (grad_p[i] + grad_p[j]) * r
                b = (
                    alpha_rho
                    * (h[i] + h[j])
                    * 0.25
                    * (sound[i] + sound[j])
                    * (grad[i] * ei[k] + grad[j] * ej[k])
                    * jump
                )
                drho_i += vol[j] * b / inv_ca[i]
                drho_j -= vol[i] * b / inv_ca[j]
            drho[j] += drho_j
            du[j] += du_j
        drho[i] += drho_i
        du[i] += du_i
