"""The named groups of arrays and numbers the kernels share.

Every kernel takes these groups instead of long argument lists. They are namedtuples of
arrays and scalars: Numba compiles a namedtuple to a struct whose fields LLVM splits into
registers, so a loop over `stage.u[i]` compiles as a loop over `u[i]` did, and (unlike
`jitclass` and `structref`, numba/numba#1681) a function taking them is cached on disk.
Each field means one thing; an array a run does not use has length 0.

- `Fixed`: per-particle data that never change (mass, the material, the EoS);
- `Leapfrog`: the integrator's state, x^k and the half-step (rho, u, e)^(k-1/2) with the
  rates of the step before;
- `Stage`: the predicted state (rho, u, e, h)^k, its sound speed and impedance, its rates;
- `Work`: the per-particle scratch of the rates and the step length, one name per slot;
- `Pairs`: the pair list of `pairs.build_pairs` and the energy scheme's per-pair work shares;
- `Bodies`: the fixed pairs and the contacts of total-Lagrangian SPH (`sph.contacts`);
- `Params`: the scheme's numbers; `Switches`: its compile-time switches (ON or OFF).
- `Segment`: what one call of `step.advance` is asked to do.
"""

from typing import NamedTuple

import numpy as np

from sphshock.thermo.eos import N_PARAMS

# A compile-time switch: a tuple whose *type* says on or off. Numba compiles (and caches)
# one specialisation per combination, and each `if len(switch)` is a constant LLVM removes.
ON = (1,)
OFF = ()


class Fixed(NamedTuple):
    mass: np.ndarray
    rho0: np.ndarray  # the material's reference density (barotropic, eq. 15)
    inv_ca: np.ndarray  # 1/Ca (barotropic, eq. 15)
    layer: np.ndarray  # int64: the particle's layer
    interface: np.ndarray  # int64: equal within one region of the spacing relaxation
    eos_kind: np.ndarray  # int64 per particle (energy scheme; `thermo.eos`), else length 0
    eos_params: np.ndarray  # (n, N_PARAMS) rows (energy scheme), else (0, N_PARAMS)


class Leapfrog(NamedTuple):
    x: np.ndarray
    rho_half: np.ndarray
    u_half: np.ndarray
    e_half: np.ndarray  # length 0 without the energy equation
    drho_prev: np.ndarray
    du_prev: np.ndarray
    de_prev: np.ndarray


class Stage(NamedTuple):
    rho: np.ndarray
    u: np.ndarray
    e: np.ndarray  # length 0 without the energy equation
    h: np.ndarray
    sound: np.ndarray  # c: fixed per material (barotropic) or of the state (energy)
    impedance: np.ndarray  # Z: rho0 c fixed per material, or rho c of the state (energy)
    drho: np.ndarray
    du: np.ndarray
    de: np.ndarray  # length 0 without the energy equation


class Work(NamedTuple):
    p: np.ndarray
    omega: np.ndarray  # Omega of eq. (12)
    inv_h: np.ndarray
    grad: np.ndarray  # 2/(h^3 sqrt(pi)): dW/dx = r grad exp(-q^2)
    inv_rho: np.ndarray
    vol: np.ndarray  # m/rho
    cont: np.ndarray  # rho/Omega
    p_omega: np.ndarray  # p/Omega
    grad_p: np.ndarray  # the renormalised grad p of delta-SPH
    renorm: np.ndarray  # its normalisation
    distance: np.ndarray  # to the nearest interface (spacing relaxation)
    approach: np.ndarray  # the fastest approach to a neighbour (step length)
    spalled: np.ndarray  # 1 where p sits at the material's p_min (energy scheme)
    u_bar: np.ndarray  # the kick's mean velocity (energy scheme, compatible update)
    F: np.ndarray  # the deformation gradient (total-Lagrangian)
    p_l: np.ndarray  # P/L = -p/L (total-Lagrangian)
    slope_u: np.ndarray  # du/dx within the particle's layer (reconstruction)
    slope_p: np.ndarray  # dp/dx within the particle's layer (reconstruction)
    slope_norm: np.ndarray  # the normalisation of both (reconstruction)


class Pairs(NamedTuple):
    start: np.ndarray  # int64 (n + 1): the pairs of i are start[i] .. start[i + 1]
    j: np.ndarray  # int64: the partner j > i
    q2i: np.ndarray  # (r/h_i)^2
    q2j: np.ndarray  # (r/h_j)^2
    ei: np.ndarray  # exp(-q_i^2)
    ej: np.ndarray  # exp(-q_j^2)
    scratch: np.ndarray  # int64, for `pairs.exp_neg`
    share_i: np.ndarray  # the work share of i (energy scheme), else length 0
    share_j: np.ndarray


class Bodies(NamedTuple):
    vol0: np.ndarray  # V0 = m/rho0
    inv_l: np.ndarray  # 1/L_i, the gradient correction
    pair_start: np.ndarray  # the fixed pairs (CSR, i < j)
    pair_j: np.ndarray
    g0: np.ndarray  # their reference kernel gradients
    edge_start: np.ndarray  # contact c: edge_idx[edge_start[c]:edge_start[c + 1]]
    edge_idx: np.ndarray
    edge_s: np.ndarray  # the edge weights s_k
    sigma: np.ndarray
    gap0: np.ndarray
    push: np.ndarray  # bool: push (unilateral) or bond
    left: np.ndarray  # the last particle of the left body of each contact
    right: np.ndarray  # the first particle of the right body
    closed: np.ndarray  # state: the contact is closed
    lam: np.ndarray  # state: the contact pressure of the last step
    gap: np.ndarray  # state: the face gap G before the last drift
    after: np.ndarray  # state: G after the last drift


class Params(NamedTuple):
    eta: float
    kappa: float
    alpha_u: float
    beta: float
    alpha_rho: float
    receding: float  # the factor of Pi on receding pairs (energy scheme)
    relax: float  # the spacing relaxation's rate, in c/h
    relax_ends: bool  # the spacing relaxation acts on the free ends too (one-sided V)
    shock_mach: float  # reconstruction: pairs approaching faster (in mean c) stay first order


class Switches(NamedTuple):
    variable_h: tuple
    viscosity: tuple
    mass_flux: tuple
    spacing_relaxation: tuple
    delta_diffusion: tuple
    omega_volume: tuple
    riemann: tuple  # the pair Riemann rates (`riemann`), not the paper's (`paper`)
    energy: tuple  # the internal-energy equation, p(rho, e)
    total_lagrangian: tuple  # total-Lagrangian bodies and contacts
    reconstruction: tuple  # riemann's pair states reconstructed to the midpoint, limited


class Segment(NamedTuple):
    t: float  # the time of the state on entry
    t_out: float  # the output time (adaptive steps stop there)
    dt_prev: float  # the step before (0 on the very first: eq. 19a-b)
    dt: float  # the fixed step (cfl = 0)
    nsteps: int  # at most this many steps
    cfl: float  # > 0: adaptive steps (`step.step_length`)
    dt_log: np.ndarray  # receives each step's length


SWITCHES = Switches._fields


def switches(**on) -> Switches:
    """Switches from truth values; every name of `Switches` must be given."""
    if set(on) != set(SWITCHES):
        raise ValueError(f"kernel switches {sorted(on)}: give exactly {', '.join(SWITCHES)}")
    return Switches(**{name: ON if on[name] else OFF for name in SWITCHES})


def new_work(n: int) -> Work:
    return Work(*(np.zeros(n) for _ in Work._fields))


def new_pairs(n: int, capacity: int, shares: bool = False) -> Pairs:
    """Pair buffers for n particles and up to `capacity` pairs (`shares`: the energy
    scheme's work shares too)."""
    share = capacity if shares else 0
    return Pairs(
        np.empty(n + 1, np.int64),
        np.empty(capacity, np.int64),
        *(np.empty(capacity) for _ in range(4)),
        np.empty(capacity, np.int64),
        np.empty(share),
        np.empty(share),
    )


def no_bodies() -> Bodies:
    """The `Bodies` of a run without total-Lagrangian bodies: every array empty."""
    ints = np.zeros(1, np.int64)  # pair_start and edge_start: one entry, zero pairs
    empty_i, empty_f = np.zeros(0, np.int64), np.zeros(0)
    return Bodies(
        empty_f, empty_f, ints, empty_i, empty_f, ints, empty_i, empty_f, empty_f, empty_f,
        np.zeros(0, np.bool_), empty_i, empty_i, np.zeros(0, np.bool_), empty_f, empty_f, empty_f,
    )  # fmt: skip


def no_eos() -> tuple[np.ndarray, np.ndarray]:
    """eos_kind and eos_params of a barotropic run (not read)."""
    return np.zeros(0, np.int64), np.zeros((0, N_PARAMS))
