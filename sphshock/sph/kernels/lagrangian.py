"""Total-Lagrangian SPH (numerics.tension = total_lagrangian; docs/tension.md).

Every layer is a body. Within a body the kernel lives in the reference coordinates X (the
t = 0 lattice): the pairs, their reference kernel gradients g0_ij = dW(X_i - X_j, h0)/dX_i
(> 0 for X_i < X_j) and the gradient correction 1/L_i are fixed at t = 0
(`sphshock.sph.contacts.build_bodies`). Per step:

  F_i   = (1/L_i) sum_j V0_j (x_j - x_i) g0_ij                  deformation gradient dx/dX
  rho_i = rho0_i / F_i,  p_i = (rho_i - rho0_i)/Ca_i,  P_i = -p_i   (1st Piola-Kirchhoff, 1D)
  m_i du_i/dt = sum_j V0_i V0_j [P_i/L_i + P_j/L_j - Pi_ij (1/L_i + 1/L_j)] g0_ij

(Bonet & Kulasegaram 2000, IJNME 47, eqs. of the corrected gradient and the total-Lagrangian
momentum equation; Belytschko, Guo, Liu & Xiao 2000, IJNME 48, the Lagrangian kernel that
removes the tensile instability; Ganzenmueller 2015, CMAME 286, the 1st Piola-Kirchhoff form
with the corrected reference gradient.) The pressure part is -dE/dx of
E = sum_i V0_i Psi(F_i), Psi' = P, Psi = rho0 e(rho0/F) of `thermo.eos.specific_energy`: the
package's mechanical energy is its Hamiltonian. Pi_ij = -alpha_u Y_i Y_j/(Y_i + Y_j) w_ij is the
`riemann` scheme's pair dissipation (docs/scheme.md), w_ij = u_j - u_i for i < j,
Y_k = Z_k + rho_k (beta/2) max(0, -w_ij); its power is <= 0. The pair force is antisymmetric
(momentum to round-off), the masses are fixed and rho = rho0/F (mass exact, no density
equation). h = eta V0 F (the reference spacing stretched) sets the time step.

Between the bodies, contacts: a kinematic constraint (a Lagrange multiplier lambda) on the
face gap G = sum_k s_k x_k / sigma - G0 over the edge particles of the two bodies, s_k the
force a uniform P = 1 puts on k (the free-surface traction of the edge), sigma = sum of the
left edge's |s|. The contact pressure lambda adds lambda s_k to the force on k; in a uniform
state it cancels the free-surface traction exactly when lambda = p. At each kick lambda is
chosen so that G = 0 after the drift (the derivation of docs/prototypes/issue17/tlsph/REPORT.md,
section 1 "Bodies and contacts"). `push` contacts take lambda >= 0: an open contact stays
open while its faces would not meet after the drift, a closed one opens when it would pull.
"""

from numba import njit

from sphshock.thermo.eos import barotropic_pressure

# Block Gauss-Seidel sweeps over the contacts (contacts share particles only in layers
# thinner than two kernel supports; otherwise one sweep is exact).
CONTACT_SWEEPS = 3
# A push contact whose faces are this close after the drift is closed even when unloaded
# (lambda = 0): the contacts of a target at rest, before a wave reaches them.
GAP_TOLERANCE = 1e-12


@njit(cache=True, nogil=True, error_model="numpy")
def deformation(x, bodies, F):
    """F_i = (1/L_i) sum_j V0_j (x_j - x_i) g0_ij over the fixed pairs (i < j stored once)."""
    pair_start, pair_j, g0 = bodies.pair_start, bodies.pair_j, bodies.g0
    vol0, inv_l = bodies.vol0, bodies.inv_l
    n = x.size
    for i in range(n):
        F[i] = 0.0
    for i in range(n):
        f_i = 0.0
        for k in range(pair_start[i], pair_start[i + 1]):
            j = pair_j[k]
            d = (x[j] - x[i]) * g0[k]
            f_i += vol0[j] * d
            F[j] += vol0[i] * d
        F[i] += f_i
    for i in range(n):
        F[i] *= inv_l[i]


@njit(cache=True, nogil=True, error_model="numpy")
def tl_rates(stage, fixed, work, bodies, par, sw):
    """rho = rho0/F and Du/Dt of the total-Lagrangian momentum equation (module docstring);
    `work.p_l` receives P/L = -p/L per particle. Pi only with `viscosity`."""
    u, rho, impedance, du = stage.u, stage.rho, stage.impedance, stage.du
    mass, rho0, inv_ca = fixed.mass, fixed.rho0, fixed.inv_ca
    F, p_l = work.F, work.p_l
    vol0, inv_l, pair_start, pair_j, g0 = (
        bodies.vol0, bodies.inv_l, bodies.pair_start, bodies.pair_j, bodies.g0
    )  # fmt: skip
    alpha_u, beta = par.alpha_u, par.beta
    n = u.size
    for i in range(n):
        rho[i] = rho0[i] / F[i]
        p_l[i] = -barotropic_pressure(rho[i], rho0[i], inv_ca[i]) * inv_l[i]  # eq. (15)
        du[i] = 0.0
    for i in range(n):
        acc = 0.0
        z_i = impedance[i]
        for k in range(pair_start[i], pair_start[i + 1]):
            j = pair_j[k]
            q = p_l[i] + p_l[j]
            if len(sw.viscosity):
                w = u[j] - u[i]
                grow = 0.5 * beta * max(0.0, -w)
                y_i = z_i + grow * rho[i]
                y_j = impedance[j] + grow * rho[j]
                q += alpha_u * y_i * y_j / (y_i + y_j) * w * (inv_l[i] + inv_l[j])
            f = vol0[i] * vol0[j] * g0[k] * q
            acc += f
            du[j] -= f
        du[i] += acc
    for i in range(n):
        du[i] /= mass[i]


@njit(cache=True, nogil=True, error_model="numpy")
def solve_contacts(x, u_half, du, mass, dt, kick, bodies):
    """Add each contact's lambda s_k/m_k to du so that after the kick u + kick du and the drift
    x + dt u the gap G of a closed contact is 0 (REPORT.md section 1): with
    rate0 = (sum s u_half + kick sum s du)/sigma and mob = sum s^2/m / sigma,
    lambda = (-G/dt - rate0)/(kick mob). push: lambda >= 0, and an open contact whose faces do
    not meet after the drift (G + dt rate0 > 0) gets lambda = 0. Block Gauss-Seidel over the
    contacts. lam, gap, after receive each contact's lambda, G and G after the drift; closed
    its new state."""
    edge_start, edge_idx, edge_s = bodies.edge_start, bodies.edge_idx, bodies.edge_s
    sigma, gap0, push = bodies.sigma, bodies.gap0, bodies.push
    closed, lam, gap, after = bodies.closed, bodies.lam, bodies.gap, bodies.after
    nc = sigma.size
    for c in range(nc):
        lam[c] = 0.0
    for _ in range(CONTACT_SWEEPS):
        for c in range(nc):
            old = lam[c]
            g = 0.0
            sv = 0.0
            sa = 0.0
            mob = 0.0
            for k in range(edge_start[c], edge_start[c + 1]):
                i = edge_idx[k]
                s = edge_s[k]
                g += s * x[i]
                sv += s * u_half[i]
                sa += s * (du[i] - old * s / mass[i])
                mob += s * s / mass[i]
            g = g / sigma[c] - gap0[c]
            rate0 = (sv + kick * sa) / sigma[c]
            mob /= sigma[c]
            if push[c] and not closed[c] and g + dt * rate0 > 0.0:
                new = 0.0
            else:
                new = (-g / dt - rate0) / (kick * mob)
                if push[c] and new < 0.0:
                    new = 0.0
            change = new - old
            if change != 0.0:
                for k in range(edge_start[c], edge_start[c + 1]):
                    i = edge_idx[k]
                    du[i] += change * edge_s[k] / mass[i]
            lam[c] = new
            gap[c] = g
            # touching after the drift (to round-off), pressed or not
            after[c] = g + dt * (rate0 + kick * mob * new)
    for c in range(nc):
        closed[c] = (lam[c] > 0.0 or after[c] <= GAP_TOLERANCE) if push[c] else True
