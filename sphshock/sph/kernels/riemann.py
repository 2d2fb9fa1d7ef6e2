"""The rates of the `riemann` scheme: impedance-weighted pair Riemann problems, barotropic
or with the internal-energy equation.

The design and its sources are in docs/scheme.md (and ../shared/notes/riemann-sph.md); the
energy equation in docs/energy.md. With `energy` the impedance of each particle is that of
its current state, Z_i = rho_i c_i(rho_i, e_i), and each pair's work shares are kept for the
compatible energy update (`compatible_energy_rates`):

    De_i/Dt = (p_i/rho_i^2) (D rho_i/Dt)_acoustic + (1/2 m_i) sum_j V_i V_j H_ij,

where (D rho_i/Dt)_acoustic is the continuity rate with the acoustic u~_ij = (Z_i u_i +
Z_j u_j)/Z_s, so that the compressional work of i is the work of i's share of the pair's
pressure force, 2 Z_j p_i g_i/(Z_s Omega_i), exactly (the same split as the momentum
equation); and H_ij = alpha_u Y_i Y_j/(Y_i + Y_j) w_ij^2 (g_i + g'_j) >= 0 is the power of
the pair dissipation Pi_ij, shared equally by i and j. Total energy sum m (u^2/2 + e) is
conserved pair by pair in the semi-discrete equations (Monaghan 1992 eq. 2.32 for the
standard form; Parshikov & Medin 2002 eqs. 27-29 for the Riemann-solver form). The
pressure-jump term of u~ (`mass_flux`) acts on rho alone, as a density diffusion that
carries no energy.

In the time loop the energy is updated in the compatible form (Owen 2014, "A compatibly
differenced total energy conserving form of SPH", Int. J. Numer. Meth. Fluids 75:749): each
pair's work shares of step k (A_ij for i, B_ij for j, `pairs.share_i`, `pairs.share_j`) are
applied with the step's mean velocities u_bar = (u^(k-1/2) + u^(k+1/2))/2,
    m_i (e_i^(k+1/2) - e_i^(k-1/2)) = dt_kick sum_j V_i V_j A_ij (u_bar_i - u_bar_j),
so that the kick changes sum m (u^2/2 + e) of the half-step state by round-off only.
"""

from numba import njit


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def limited(slope_half, half_jump):
    """The half-slope s = (df/dx)_i (x_m - x_i) limited against the half-jump d = (f_j -
    f_i)/2 of the pair: van Albada's phi(r) = (r^2 + r)/(r^2 + 1) (van Albada, van Leer &
    Roberts 1982; Toro 2009 sec. 14.4) of r = s/d, zero where s and d differ in sign and
    capped at 1, so that f_L = f_i + phi d and f_R = f_j - phi' d never cross: the
    reconstructed jump f_R - f_L = (2 - phi - phi') d keeps the sign of d and is no larger,
    and the pair's dissipation stays non-negative. phi(1) = 1: a linear field leaves no jump."""
    if slope_half * half_jump <= 0.0:
        return 0.0
    if abs(slope_half) >= abs(half_jump):  # r >= 1: phi(r) >= 1, capped
        return half_jump
    s, d = slope_half, half_jump
    return s * d * (s + d) / (s * s + d * d)  # d phi(s/d), one division


@njit(cache=True, nogil=True, error_model="numpy")
def layer_slopes(x, stage, fixed, work, pairs):
    """Per particle du/dx and dp/dx from the neighbours of its own layer (a gradient across a
    layer boundary is a jump, not a slope), normalised so that a linear field's is exact:
        (df/dx)_i = sum_j V_j (f_j - f_i) r_ij w_ij / sum_j V_j r_ij^2 w_ij,
    w_ij = |dW_ij(h_i)/dx_i| / r_ij (the kernel-gradient-weighted least squares of
    Price 2012 sec. 2.3 in 1D). A particle without a neighbour in its layer gets slope 0."""
    pair_start, pair_j, ei, ej = pairs.start, pairs.j, pairs.ei, pairs.ej
    u, p, vol, grad, layer = stage.u, work.p, work.vol, work.grad, fixed.layer
    slope_u, slope_p, norm = work.slope_u, work.slope_p, work.slope_norm
    n = x.size
    for i in range(n):
        slope_u[i] = 0.0
        slope_p[i] = 0.0
        norm[i] = 0.0
    for i in range(n):
        su = sp = sn = 0.0
        for k in range(pair_start[i], pair_start[i + 1]):
            j = pair_j[k]
            if layer[i] != layer[j]:
                continue
            r = x[j] - x[i]
            wi = vol[j] * grad[i] * ei[k] * r
            wj = vol[i] * grad[j] * ej[k] * r
            du, dp = u[j] - u[i], p[j] - p[i]
            su += wi * du
            sp += wi * dp
            sn += wi * r
            slope_u[j] += wj * du
            slope_p[j] += wj * dp
            norm[j] += wj * r
        slope_u[i] += su
        slope_p[i] += sp
        norm[i] += sn
    for i in range(n):
        if norm[i] > 0.0:
            slope_u[i] /= norm[i]
            slope_p[i] /= norm[i]


@njit(cache=True, nogil=True, error_model="numpy")
def riemann_pair_rates(x, stage, fixed, work, pairs, par, sw):
    """Rates D rho/Dt and Du/Dt of the `riemann` scheme (docs/scheme.md), pair by pair.

    An acoustic Riemann problem at each pair's midpoint (Parshikov & Medin 2002; Rezavand,
    Zhang & Hu 2020), with Z = `stage.impedance` and Z_s = Z_i + Z_j:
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

    With `energy` (the module text): Pi of a receding pair is scaled by `par.receding`
    unless one of the two sits at its p_min (`work.spalled`), and the pair's work shares go
    to `pairs.share_i`, `pairs.share_j`. The two forms group the pressure force and Pi's
    product differently (per share, or summed), each as its scheme was published, so that
    the results of both stay what they were to the last bit.
    Per particle (`work`, from `step.rates`): 2/(h^3 sqrt(pi)), 1/rho, V = m/rho, rho/Omega
    and p/Omega; the kernel gradients of a pair as in `paper.pair_rates` (r_ij = -1 for
    i < j).
    """
    pair_start, pair_j, ei, ej = pairs.start, pairs.j, pairs.ei, pairs.ej
    share_i, share_j = pairs.share_i, pairs.share_j
    u, impedance, sound, drho, du = stage.u, stage.impedance, stage.sound, stage.drho, stage.du
    rho = stage.rho
    p, grad, inv_rho, vol, cont, p_omega = (
        work.p, work.grad, work.inv_rho, work.vol, work.cont, work.p_omega
    )  # fmt: skip
    layer, spalled = fixed.layer, work.spalled
    alpha_u, beta, alpha_rho, receding = par.alpha_u, par.beta, par.alpha_rho, par.receding
    energy = sw.energy
    n = x.size
    for i in range(n):
        drho[i] = 0.0
        du[i] = 0.0
    if len(sw.reconstruction):
        layer_slopes(x, stage, fixed, work, pairs)
    slope_u, slope_p = work.slope_u, work.slope_p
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
            w = u[j] - u[i]  # w_ij = (u_i - u_j) r_ij, r_ij = -1
            boundary = layer[i] != layer[j]
            # the reconstruction's share: 1 for a pair approaching slower than shock_mach
            # mean sound speeds (or receding), 0 from twice that on (a shock's front, an
            # impact's start-up: full dissipation), linear between so that no pair switches
            share = 0.0
            if len(sw.reconstruction):
                mach = (u[i] - u[j]) / (0.5 * (sound[i] + sound[j]))
                share = min(1.0, max(0.0, 2.0 - mach / par.shock_mach))
            if share > 0.0:
                # the states reconstructed to the midpoint, limited, each side by the slope
                # of its own layer: the jumps left are O(h^2) where the flow is smooth, O(1)
                # at a discontinuity (u and p are continuous across a contact; docs/scheme.md)
                half, half_u = 0.5 * r, 0.5 * w
                w -= share * (
                    limited(slope_u[i] * half, half_u) + limited(slope_u[j] * half, half_u)
                )
            if len(sw.mass_flux) and boundary:
                p_jump = p[j] - p[i]
                if len(sw.reconstruction):
                    if share > 0.0:
                        half, half_p = 0.5 * r, 0.5 * p_jump  # p_R - p_L, as u's
                        p_jump -= share * (
                            limited(slope_p[i] * half, half_p) + limited(slope_p[j] * half, half_p)
                        )
                    # the impedances of the compressed states, rho c where above rho0 c: on
                    # rho0 c the term of 27x compressed matter is 27x too strong (docs/scheme.md)
                    z_ci = max(z_i, rho[i] * sound[i])
                    z_cj = max(z_j, rho[j] * sound[j])
                    u_star -= alpha_rho * p_jump / (z_ci + z_cj)
                else:
                    u_star -= alpha_rho * p_jump * inv_zs  # r_ij = -1
            drho_i += cont[i] * vol[j] * 2.0 * (u[i] - u_star) * dwi
            drho[j] -= cont[j] * vol[i] * 2.0 * (u[j] - u_star) * dwj
            a = b = 0.0
            if len(energy):
                # i's work is V_i V_j a (u_i - u_j) = m_i (p_i/rho_i^2) times its acoustic
                # continuity rate (the compressional work), j's V_i V_j b (u_i - u_j)
                a = 2.0 * inv_zs * z_j * p_omega[i] * dwi  # i's share of the pressure force
                b = 2.0 * inv_zs * z_i * p_omega[j] * dwj
                f = a + b
            else:
                f = 2.0 * inv_zs * (z_j * p_omega[i] * dwi + z_i * p_omega[j] * dwj)
            if len(sw.viscosity):
                # the impedances of an approaching pair, grown for a strong shock
                grow = 0.5 * beta * max(0.0, -w)
                zs_i = z_i + grow / inv_rho[i]
                zs_j = z_j + grow / inv_rho[j]
                if len(energy):
                    y = alpha_u * zs_i * zs_j / (zs_i + zs_j) * (dwi + dwj)
                    if w > 0.0 and spalled[i] + spalled[j] == 0.0:
                        y *= receding  # a receding pair of spalled material keeps its full Pi
                    f -= y * w
                    a -= 0.5 * y * w  # half of the pair's dissipated power each
                    b -= 0.5 * y * w
                else:
                    f -= alpha_u * zs_i * zs_j / (zs_i + zs_j) * w * (dwi + dwj)
            if len(energy):
                share_i[k] = a  # the work of i: V_i V_j a (u_i - u_j)
                share_j[k] = b
            du_i -= vol[j] * inv_rho[i] * f
            du[j] += vol[i] * inv_rho[j] * f
        drho[i] += drho_i
        du[i] += du_i


@njit(cache=True, nogil=True, error_model="numpy")
def compatible_energy_rates(lf, stage, work, pairs, kick):
    """De/Dt of a kick in the compatible form (the module text): the work shares of the
    rates on the mean velocities u_bar = u_half + kick du/2."""
    pair_start, pair_j, share_i, share_j = pairs.start, pairs.j, pairs.share_i, pairs.share_j
    u_half, du, de, u_bar = lf.u_half, stage.du, stage.de, work.u_bar
    vol, inv_rho = work.vol, work.inv_rho
    n = u_half.size
    for i in range(n):
        u_bar[i] = u_half[i] + 0.5 * kick * du[i]
        de[i] = 0.0
    for i in range(n):
        de_i = 0.0
        for k in range(pair_start[i], pair_start[i + 1]):
            j = pair_j[k]
            relative = u_bar[i] - u_bar[j]
            de_i += vol[j] * inv_rho[i] * share_i[k] * relative
            de[j] += vol[i] * inv_rho[j] * share_j[k] * relative
        de[i] += de_i
