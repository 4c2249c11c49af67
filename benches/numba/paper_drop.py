"""The planar drop of problems/paper.toml, ported to Python and compiled with numba.

A reference implementation for measuring rotordrop's drop against a compiled DOPRI5 of the
same model (docs/accuracy.md, "A compiled reference: numba"). It covers exactly the options
paper.toml chooses: elastic buffer, stick-slip friction with the Karnopp window, spin-only
slip, the paper-linearised ball set, Palmgren drag with its sign ramp, no race gravity. The
equations are those of src/model/ (drop.rs, contact.rs, friction.rs, bearing.rs,
levitated.rs, brake.rs; docs/model.md), the integrator that of src/integrator/ (Dormand-Prince
5(4), the same PI controller, error norm, step limits and FSAL), and the peak force is
located between step ends as src/simulation.rs and src/metrics/accumulator.rs do. The energy
account, temperatures, whirl classes and every other metric are left out: the reference
computes the peak force, its time, the largest rotor orbit radius and the smallest rotor -
sleeve gap.

    from paper_drop import load_problem, Drop
    drop = Drop(load_problem("problems/paper.toml", {"rotor.speed_rpm": 30000.0}))
    print(drop.run(scale=0.01))
"""

import cmath
import math
import time
import tomllib

import numpy as np
from numba import njit

N = 16
# The race centre's velocity in the state (`initial_state`'s layout).
RACE_VELOCITY = slice(12, 14)

# Parameter vector entries (`Drop.params`).
(M_R, M_S, M_B, J_R, J_B, R_S, R_B, E_R, K_F, C_F, C_B, C, S, G, K_C, ALPHA, MU_D, MU_S,
 WINDOW, K_TOTAL, BALL_CLEARANCE, F_L_D_M, VISCOUS, NU0, SIGN_SPEED, BRAKE) = range(26)
N_PARAMS = 26

# Dormand-Prince 5(4) (src/integrator/tableau.rs); the drop is autonomous, so no stage times.
A = np.array([
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
])
E = np.array([71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
              22.0 / 525.0, -1.0 / 40.0])
D = np.array([-12715105075.0 / 11282082432.0, 0.0, 87487479700.0 / 32700410799.0,
              -10690763975.0 / 1880347072.0, 701980252875.0 / 199316789632.0,
              -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0])

# PI controller (src/integrator/controller.rs).
SAFETY = 0.9
BETA = 0.04
ALPHA_I = 0.2 - 0.75 * BETA
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0

# Golden-section iterations of the peak search (src/simulation.rs).
PEAK_ITERATIONS = 40
# A penetration this many clearances deep stops the run as diverged (src/simulation.rs).
DIVERGED_CLEARANCES = 10.0
# `nu_0 n` (cSt rpm) below which the viscous drag takes its floor (src/model/bearing.rs).
VISCOUS_FLOOR_PRODUCT = 2000.0

# Entries of the result vector of `integrate`.
(R_PEAK, R_PEAK_TIME, R_FIRST_IMPACT_PEAK, R_MAX_ROTOR_RADIUS, R_MAX_BUFFER_PENETRATION,
 R_ACCEPTED, R_REJECTED, R_RHS, R_STATUS, R_END_TIME, R_IMPULSE) = range(11)
STATUS = {0: "ok", 1: "step budget", 2: "step collapsed", 3: "non-finite", 4: "diverged"}


def load_problem(path, overrides=None):
    """The problem file at `path` as nested dicts, with `{"section.key": value}` applied."""
    with open(path, "rb") as f:
        problem = tomllib.load(f)
    for key, value in (overrides or {}).items():
        section, name = key.split(".")
        problem[section][name] = value
    model = problem["model"]
    wanted = {"friction": "stick_slip", "slip": "spin_only",
              "catcher_bearing": "paper_linearised", "buffer": "elastic", "race_gravity": False}
    for key, value in wanted.items():
        if model[key] != value:
            raise ValueError(f"{path}: model.{key} = {model[key]!r}; this port has only {value!r}")
    return problem


def race_contact_stiffness(cb, inner):
    """`K` (N/m^1.5) of one ball-race contact by Hamrock-Brewe (src/model/hertz_stress.rs)."""
    d_b, d_m = cb["ball_diameter_m"], cb["pitch_diameter_m"]
    sign = -1.0 if inner else 1.0
    r_x = d_b * (d_m + sign * d_b) / (2.0 * d_m)
    r_y = cb["conformity"] * d_b / (2.0 * cb["conformity"] - 1.0)
    e_eff = cb["youngs_modulus_pa"] / (1.0 - cb["poisson_ratio"] * cb["poisson_ratio"])
    ratio = r_y / r_x
    k = 1.0339 * ratio ** 0.636
    e_int = 1.0003 + 0.5968 / ratio
    f_int = 1.5277 + 0.6023 * math.log(ratio)
    radius = 1.0 / (1.0 / r_x + 1.0 / r_y)
    return math.pi * k * e_eff * math.sqrt(2.0 * e_int * radius / (9.0 * f_int ** 3))


def ball_stiffness(cb):
    """`K_n` (N/m^1.5): inner and outer contacts in series, or the file's override."""
    if "ball_stiffness_n_per_m1_5" in cb:
        return cb["ball_stiffness_n_per_m1_5"]
    k_i = race_contact_stiffness(cb, True)
    k_o = race_contact_stiffness(cb, False)
    return (k_i ** (-2.0 / 3.0) + k_o ** (-2.0 / 3.0)) ** -1.5


def ball_directions(cb):
    """`sin psi_i`, `cos psi_i` of eq. 9 in the mirror order 0, 1, -1, 2, -2, ... of
    src/model/bearing.rs, the ball opposite the first taking exactly `-sin(offset)`."""
    count = cb["ball_count"]
    offset = math.radians(cb["ball_offset_deg"])
    sin_psi, cos_psi = np.zeros(count), np.zeros(count)
    for i in range(count):
        k = i // 2 + 1 if i % 2 == 1 else -(i // 2)
        if 2 * abs(k) == count:
            sin, cos = -math.sin(offset), -math.cos(offset)
        else:
            angle = 2.0 * math.pi * k / count + offset
            sin, cos = math.sin(angle), math.cos(angle)
        sin_psi[i], cos_psi[i] = sin, cos
    return sin_psi, cos_psi


def cdiv(a, b):
    """Complex division in num-complex's textbook form, as rotordrop divides."""
    den = b.real * b.real + b.imag * b.imag
    return complex((a.real * b.real + a.imag * b.imag) / den,
                   (a.imag * b.real - a.real * b.imag) / den)


def initial_state(problem):
    """The drop's initial state: the levitated synchronous steady state of eq. 1 at the drop
    instant (src/model/levitated.rs, src/simulation.rs `initial_state`)."""
    rotor, sleeve = problem["rotor"], problem["sleeve"]
    buffer, amb = problem["buffer"], problem["amb"]
    g = problem["model"]["gravity_m_per_s2"]
    m_r, m_s = rotor["mass_kg"], sleeve["mass_kg"]
    k_mb, c_mb = amb["stiffness_n_per_m"], amb["damping_n_s_per_m"]
    k_f, c_f = buffer["stiffness_n_per_m"], buffer["damping_n_s_per_m"]
    omega = rotor["speed_rpm"] * math.pi / 30.0
    forcing = complex(m_r * rotor["eccentricity_m"] * omega * omega, 0.0)
    i_omega = complex(0.0, omega)
    rotor_sag = (m_r + m_s) * g / k_mb
    sleeve_sag = rotor_sag + m_s * g / k_f
    coupling = -(complex(k_f) + i_omega * c_f)
    a11 = complex(k_mb + k_f - omega * omega * m_r) + i_omega * (c_mb + c_f)
    a22 = complex(k_f - omega * omega * m_s) + i_omega * c_f
    det = a11 * a22 - coupling * coupling
    rotor_orbit = cdiv(a22 * forcing, det)
    sleeve_orbit = cdiv(-coupling * forcing, det)

    along = math.radians(amb["drop_phase_deg"]) * math.copysign(1.0, omega)
    phase = along - cmath.phase(rotor_orbit) if abs(rotor_orbit) > 0.0 else along
    rotation = complex(math.cos(phase), math.sin(phase))
    y = np.zeros(N)
    for i, sag, orbit in ((0, rotor_sag, rotor_orbit), (2, sleeve_sag, sleeve_orbit)):
        w = orbit * rotation
        v = complex(0.0, omega) * w
        y[i], y[i + 1] = sag + w.real, w.imag
        y[i + 8], y[i + 9] = v.real, v.imag
    turns = phase / math.tau
    y[6] = phase - math.tau * math.copysign(math.floor(abs(turns) + 0.5), turns)
    y[14] = omega
    return y


# Evans's cube root (src/model/cube_root.rs): the biased exponent's third less the estimate's
# mean error, in the high word's units, and the inverse cube root's correction polynomial.
CUBE_ROOT_BIAS = np.uint64(715_094_163)
P0 = 1.875_951_824_271_77
P1 = -1.884_979_795_433_771_7
P2 = 1.621_429_720_105_354_5
P3 = -0.758_397_934_778_766
P4 = 0.145_996_192_886_612_45


@njit(cache=True)
def to_bits(x):
    """The bits of the float `x`, as Rust's `f64::to_bits`."""
    return np.float64(x).view(np.uint64)


@njit(cache=True)
def from_bits(b):
    """The float of the bits `b`, as Rust's `f64::from_bits`."""
    return np.uint64(b).view(np.float64)


@njit(cache=True)
def cube_root(x):
    """`x^(1/3)` within one ulp, operation for operation as rotordrop's `cube_root`: a bit
    estimate, a polynomial to 23 bits, rounding to 23 bits, one Newton step. Zero, subnormal,
    infinite and NaN inputs, which rotordrop hands to the library's `cbrt`, take `np.cbrt`
    here; the drag never passes one (its `nu_0 n` is at least the viscous floor's)."""
    high = (to_bits(x) >> np.uint64(32)) & np.uint64(0x7FFF_FFFF)
    if high < np.uint64(0x0010_0000) or high >= np.uint64(0x7FF0_0000):
        return np.cbrt(x)
    t = math.copysign(from_bits((high // np.uint64(3) + CUBE_ROOT_BIAS) << np.uint64(32)), x)
    r = (t * t) * (t / x)
    t *= (P0 + r * (P1 + r * P2)) + ((r * r) * r) * (P3 + r * P4)
    t = from_bits((to_bits(t) + np.uint64(0x8000_0000)) & np.uint64(0xFFFF_FFFF_C000_0000))
    q = x / (t * t)
    return t + t * ((q - t) / (t + t + q))


@njit(cache=True)
def gap(ix, iy, ivx, ivy, ox, oy, ovx, ovy, clearance):
    """An inner body at (ix, iy) in an outer one at (ox, oy) (src/model/contact.rs
    `Gap::between`): the unit normal, the penetration `|d| - clearance` (m) and its rate."""
    dx, dy = ix - ox, iy - oy
    dist = math.sqrt(dx * dx + dy * dy)
    if dist > 1e-300:
        nx, ny = dx / dist, dy / dist
    else:
        nx, ny = 1.0, 0.0
    return nx, ny, dist - clearance, (ivx - ovx) * nx + (ivy - ovy) * ny


@njit(cache=True)
def contact_force(k_c, alpha, penetration, rate):
    """Eqs. 10 and 12: `K_c delta^(10/9) (1 + 1.5 alpha delta')`, never pulling."""
    if penetration <= 0.0:
        return 0.0
    return max(k_c * penetration ** (10.0 / 9.0) * (1.0 + 1.5 * alpha * rate), 0.0)


@njit(cache=True)
def ball_stiffnesses(sin_psi, cos_psi, sin_turn, cos_turn, pbx, pby, p):
    """One ball's `3/2 n_cb K_n zeta^(1/2) (sin^2, cos^2)` of eq. 7, its line `psi` turned by
    the sleeve's direction `phi` (eq. 9)."""
    s = sin_psi * cos_turn + cos_psi * sin_turn
    c = cos_psi * cos_turn - sin_psi * sin_turn
    zeta = pbx * s + pby * c - p[BALL_CLEARANCE]
    if zeta > 0.0:
        k_ball = 1.5 * p[K_TOTAL] * math.sqrt(zeta)
        return k_ball * s * s, k_ball * c * c
    return 0.0, 0.0


@njit(cache=True)
def rhs(y, p, sin_psi, cos_psi, dy):
    """The drop's state derivative into `dy` (src/model/drop.rs `evaluate`); returns the race
    force `F_n` (N), the sleeve - race and the rotor - sleeve penetrations (m)."""
    g = p[G]
    # Sleeve - inner race contact, eqs. 10-11.
    nx, ny, pen, rate = gap(y[2], y[3], y[10], y[11], y[4], y[5], y[12], y[13], p[C])
    f_n = contact_force(p[K_C], p[ALPHA], pen, rate)
    tx, ty = -ny, nx

    # Eqs. 7-8, the ball set turned by the sleeve's direction; each ball is added to its
    # mirror partner before the running sum, in src/model/bearing.rs's order.
    pbx, pby = y[4], y[5]
    count = sin_psi.shape[0]
    kx, ky = ball_stiffnesses(sin_psi[0], cos_psi[0], nx, ny, pbx, pby, p)
    i = 1
    while i < count:
        ax, ay = ball_stiffnesses(sin_psi[i], cos_psi[i], nx, ny, pbx, pby, p)
        cx, cy = 0.0, 0.0
        if i + 1 < count:
            cx, cy = ball_stiffnesses(sin_psi[i + 1], cos_psi[i + 1], nx, ny, pbx, pby, p)
        kx += ax + cx
        ky += ay + cy
        i += 2
    ball_x, ball_y = pbx * kx, pby * ky

    # Palmgren drag (eqs. 5-6), its sign ramped over the sign speed; the brake likewise.
    omega_b = y[15]
    product = p[NU0] * abs(omega_b) * 30.0 / math.pi
    if product >= VISCOUS_FLOOR_PRODUCT:
        cb = cube_root(product)
        viscous = p[VISCOUS] * cb * cb
    else:
        viscous = p[VISCOUS] * 160.0
    torque_b = (p[F_L_D_M] * f_n + viscous) * min(max(omega_b / p[SIGN_SPEED], -1.0), 1.0)
    omega_r = y[14]
    torque_r = p[BRAKE] * min(max(omega_r / p[SIGN_SPEED], -1.0), 1.0)

    # Unbalance: u = u0 + theta_r'' m_r e_r (sin, -cos).
    sin_r, cos_r = math.sin(y[6]), math.cos(y[6])
    u0_scale = p[M_R] * p[E_R] * omega_r * omega_r
    u0x, u0y = cos_r * u0_scale, sin_r * u0_scale
    arm = p[M_R] * p[E_R]
    armx, army = sin_r * arm, -cos_r * arm

    # Rotor - sleeve contact (eqs. 12-13) and the buffer's spring and damper.
    mx, my, b_pen, b_rate = gap(y[0], y[1], y[8], y[9], y[2], y[3], y[10], y[11], p[S])
    ex, ey = y[0] - y[2], y[1] - y[3]
    f_nr = contact_force(p[K_C], p[ALPHA], b_pen, b_rate)
    spx = -ex * p[K_F] - (y[8] - y[10]) * p[C_F]
    spy = -ey * p[K_F] - (y[9] - y[11]) * p[C_F]
    rotor_x = spx - mx * f_nr + g * p[M_R] + u0x
    rotor_y = spy - my * f_nr + u0y
    sleeve_x = -spx + mx * f_nr - nx * f_n + g * p[M_S]
    sleeve_y = -spy + my * f_nr - ny * f_n
    race_x = -ball_x - y[12] * p[C_B]
    race_y = -ball_y - y[13] * p[C_B]

    # Friction, eqs. 14-16: slide outside the Karnopp window, else roll up to mu_s.
    v_slip = p[R_S] * omega_r - p[R_B] * omega_b
    if f_n <= 0.0:
        f_t = 0.0
    elif abs(v_slip) > p[WINDOW]:
        f_t = p[MU_D] * f_n * math.copysign(1.0, v_slip)
    else:
        a = p[R_B] * torque_b / p[J_B] - p[R_S] * torque_r / p[J_R]
        b = -(p[R_S] * p[R_S] / p[J_R] + p[R_B] * p[R_B] / p[J_B])
        needed = -a / b
        if abs(needed) <= p[MU_S] * f_n:
            f_t = needed
        else:
            f_t = p[MU_D] * f_n * math.copysign(1.0, needed)

    alpha_r = -(f_t * p[R_S] + torque_r) / p[J_R]
    alpha_b = (f_t * p[R_B] - torque_b) / p[J_B]
    dy[0], dy[1] = y[8], y[9]
    dy[2], dy[3] = y[10], y[11]
    dy[4], dy[5] = y[12], y[13]
    dy[6], dy[7] = omega_r, omega_b
    dy[8] = (rotor_x + armx * alpha_r) / p[M_R]
    dy[9] = (rotor_y + army * alpha_r) / p[M_R]
    dy[10] = (sleeve_x - tx * f_t) / p[M_S]
    dy[11] = (sleeve_y - ty * f_t) / p[M_S]
    dy[12] = (race_x + nx * f_n + tx * f_t) / p[M_B]
    dy[13] = (race_y + ny * f_n + ty * f_t) / p[M_B]
    dy[14] = alpha_r
    dy[15] = alpha_b
    return f_n, pen, b_pen


@njit(cache=True)
def interpolate(dense, t0, t1, t, out):
    """Hairer's order-4 continuous extension of one step at `t` into `out`."""
    s = (t - t0) / (t1 - t0)
    s1 = 1.0 - s
    for m in range(N):
        out[m] = dense[0, m] + (dense[1, m] + (dense[2, m] + (dense[3, m] + dense[4, m] * s1)
                                               * s) * s1) * s


@njit(cache=True)
def race_force_on(prev, prev_t0, t_mid, here, here_t1, t, p, sin_psi, cos_psi, y, dy):
    """`F_n` on the two steps' continuous extension at `t`."""
    if t < t_mid:
        interpolate(prev, prev_t0, t_mid, t, y)
    else:
        interpolate(here, t_mid, here_t1, t, y)
    return rhs(y, p, sin_psi, cos_psi, dy)[0]


@njit(cache=True)
def locate_peak(prev, prev_t0, t_mid, here, here_t1, p, sin_psi, cos_psi, y, dy):
    """Golden-section search for the largest `F_n` over two consecutive steps; returns the
    time, the force and the force evaluations spent."""
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    a, b = prev_t0, here_t1
    c = b - ratio * (b - a)
    d = a + ratio * (b - a)
    fc = race_force_on(prev, prev_t0, t_mid, here, here_t1, c, p, sin_psi, cos_psi, y, dy)
    fd = race_force_on(prev, prev_t0, t_mid, here, here_t1, d, p, sin_psi, cos_psi, y, dy)
    for _ in range(PEAK_ITERATIONS):
        if fc > fd:
            b = d
            d = c
            fd = fc
            c = b - ratio * (b - a)
            fc = race_force_on(prev, prev_t0, t_mid, here, here_t1, c, p, sin_psi, cos_psi, y, dy)
        else:
            a = c
            c = d
            fc = fd
            d = a + ratio * (b - a)
            fd = race_force_on(prev, prev_t0, t_mid, here, here_t1, d, p, sin_psi, cos_psi, y, dy)
    fm = race_force_on(prev, prev_t0, t_mid, here, here_t1, t_mid, p, sin_psi, cos_psi, y, dy)
    best_t, best_f = t_mid, -math.inf
    if fc > best_f:
        best_t, best_f = c, fc
    if fd > best_f:
        best_t, best_f = d, fd
    if fm > best_f:
        best_t, best_f = t_mid, fm
    return best_t, best_f, PEAK_ITERATIONS + 3


@njit(cache=True)
def integrate(y0, p, sin_psi, cos_psi, rtol, atol, h_initial, h_max, h_min, max_steps, t_end,
              weight, first_impact_window, diverged_race, diverged_buffer, midpoint):
    """DOPRI5 with PI step control over the drop (src/integrator/mod.rs `integrate`), the
    race-force peaks located between step ends (src/simulation.rs `PeakFinder`) for the
    metrics of src/metrics/accumulator.rs. With `midpoint`, also the forces at every accepted
    step's midpoint, the evaluation rotordrop's energy account spends there, here for the
    race force's impulse. Returns the result vector (`R_*` entries)."""
    out = np.zeros(11)
    impulse = 0.0
    k = np.zeros((7, N))
    y = y0.copy()
    y_new = np.zeros(N)
    yi = np.zeros(N)
    scratch_y = np.zeros(N)
    scratch_dy = np.zeros(N)
    dense = np.zeros((5, N))
    prev_dense = np.zeros((5, N))
    prev_t0 = 0.0
    have_prev = False

    # The metrics' state (src/metrics/accumulator.rs): peaks, the first-impact window, radii.
    peak, peak_time, first_impact_peak = 0.0, 0.0, 0.0
    first_full_load = -1.0
    max_rotor_radius = 0.0
    max_buffer_penetration = -math.inf

    f0, _, pen0 = rhs(y, p, sin_psi, cos_psi, k[0])
    rhs_count = 1
    # The initial state enters the metrics as the step [0, 0].
    if f0 >= weight:
        first_full_load = 0.0
    if f0 > peak:
        peak, peak_time = f0, 0.0
    if first_full_load >= 0.0 and 0.0 <= first_full_load + first_impact_window:
        first_impact_peak = max(first_impact_peak, f0)
    max_rotor_radius = max(max_rotor_radius, math.hypot(y[0], y[1]))
    max_buffer_penetration = max(max_buffer_penetration, pen0)
    force_before, force_at_t0 = 0.0, f0

    previous_error = 1e-4
    rejected_last = False
    accepted, rejected = 0, 0
    t = 0.0
    h = min(min(max(h_initial, h_min), h_max), t_end - t)
    status = 0
    while t < t_end:
        if accepted + rejected >= max_steps:
            status = 1
            break
        last = t + h >= t_end
        if last:
            h = t_end - t
        f_end, race_end, pen_end = 0.0, 0.0, 0.0
        for i in range(1, 7):
            for m in range(N):
                yi[m] = y[m]
            for j in range(i):
                if A[i, j] != 0.0:
                    w = h * A[i, j]
                    for m in range(N):
                        yi[m] += k[j, m] * w
            f_end, race_end, pen_end = rhs(yi, p, sin_psi, cos_psi, k[i])
        for m in range(N):
            y_new[m] = yi[m]
        rhs_count += 6
        total = 0.0
        for m in range(N):
            err = 0.0
            for i in range(7):
                if E[i] != 0.0:
                    err += k[i, m] * (h * E[i])
            scale = atol[m] + rtol * max(abs(y[m]), abs(y_new[m]))
            r = err / scale
            total += r * r
        error = math.sqrt(total / N)

        # PI controller (src/integrator/controller.rs).
        if not math.isfinite(error):
            accept = False
            rejected_last = True
            h_next = h * MIN_FACTOR
        elif error <= 1.0:
            raw = SAFETY * max(error, 1e-10) ** (-ALPHA_I) * previous_error ** BETA
            factor = min(max(raw, MIN_FACTOR), MAX_FACTOR)
            if rejected_last:
                factor = min(factor, 1.0)
            previous_error = max(error, 1e-4)
            rejected_last = False
            accept = True
            h_next = h * factor
        else:
            factor = min(max(SAFETY * error ** (-0.2), MIN_FACTOR), 1.0)
            rejected_last = True
            accept = False
            h_next = h * factor

        if accept:
            for m in range(N):
                ydiff = y_new[m] - y[m]
                bspl = k[0, m] * h - ydiff
                dense[0, m] = y[m]
                dense[1, m] = ydiff
                dense[2, m] = bspl
                dense[3, m] = ydiff - k[6, m] * h - bspl
                r5 = 0.0
                for i in range(7):
                    if D[i] != 0.0:
                        r5 += k[i, m] * (h * D[i])
                dense[4, m] = r5
            t_new = t_end if last else t + h
            accepted += 1
            if midpoint:
                interpolate(dense, t, t_new, 0.5 * (t + t_new), scratch_y)
                impulse += rhs(scratch_y, p, sin_psi, cos_psi, scratch_dy)[0] * (t_new - t)
                rhs_count += 1

            # A step end where F_n rose and now falls brackets a peak (src/simulation.rs).
            in_first_impact = first_full_load >= 0.0 and t <= first_full_load + first_impact_window
            holds = force_at_t0 >= peak or (in_first_impact and force_at_t0 >= first_impact_peak)
            if have_prev and force_at_t0 > force_before and force_at_t0 >= f_end and holds:
                t_peak, f_peak, spent = locate_peak(prev_dense, prev_t0, t, dense, t_new, p,
                                                    sin_psi, cos_psi, scratch_y, scratch_dy)
                rhs_count += spent
                if f_peak > peak:
                    peak, peak_time = f_peak, t_peak
                if first_full_load >= 0.0 and t_peak <= first_full_load + first_impact_window:
                    first_impact_peak = max(first_impact_peak, f_peak)
            force_before, force_at_t0 = force_at_t0, f_end
            for i in range(5):
                for m in range(N):
                    prev_dense[i, m] = dense[i, m]
            prev_t0 = t
            have_prev = True

            if race_end > diverged_race or pen_end > diverged_buffer:
                status = 4
                t = t_new
                break

            # The step end enters the metrics.
            if first_full_load < 0.0 and f_end >= weight:
                first_full_load = t_new
            if f_end > peak:
                peak, peak_time = f_end, t_new
            if first_full_load >= 0.0 and t_new <= first_full_load + first_impact_window:
                first_impact_peak = max(first_impact_peak, f_end)
            max_rotor_radius = max(max_rotor_radius, math.hypot(y_new[0], y_new[1]))
            max_buffer_penetration = max(max_buffer_penetration, pen_end)

            t = t_new
            for m in range(N):
                y[m] = y_new[m]
                k[0, m] = k[6, m]
        else:
            rejected += 1
        h = min(h_next, h_max)
        if h < h_min:
            if accept and math.isfinite(error):
                h = h_min
                continue
            status = 2 if math.isfinite(error) else 3
            break

    out[R_PEAK] = peak
    out[R_PEAK_TIME] = peak_time
    out[R_FIRST_IMPACT_PEAK] = first_impact_peak
    out[R_MAX_ROTOR_RADIUS] = max_rotor_radius
    out[R_MAX_BUFFER_PENETRATION] = max_buffer_penetration
    out[R_ACCEPTED] = accepted
    out[R_REJECTED] = rejected
    out[R_RHS] = rhs_count
    out[R_STATUS] = status
    out[R_END_TIME] = t
    out[R_IMPULSE] = impulse
    return out


class Drop:
    """One problem's drop, its constants resolved once, integrated by `run`."""

    def __init__(self, problem):
        rotor, sleeve, buffer = problem["rotor"], problem["sleeve"], problem["buffer"]
        cb, contact, sim = problem["catcher_bearing"], problem["contact"], problem["simulation"]
        r_b = cb["bore_diameter_m"] / 2.0
        d_m_mm = cb["pitch_diameter_m"] * 1e3
        p = np.zeros(N_PARAMS)
        p[M_R], p[M_S], p[M_B] = rotor["mass_kg"], sleeve["mass_kg"], cb["race_mass_kg"]
        p[J_R], p[J_B] = rotor["polar_inertia_kg_m2"], cb["race_inertia_kg_m2"]
        p[R_B], p[R_S] = r_b, r_b - sleeve["race_clearance_m"]
        p[E_R] = rotor["eccentricity_m"]
        p[K_F], p[C_F] = buffer["stiffness_n_per_m"], buffer["damping_n_s_per_m"]
        p[C_B] = cb["damping_n_s_per_m"]
        p[C], p[S] = sleeve["race_clearance_m"], buffer["rotor_clearance_m"]
        p[G] = problem["model"]["gravity_m_per_s2"]
        p[K_C], p[ALPHA] = contact["stiffness_n_per_m10_9"], contact["damping_alpha_s_per_m"]
        p[MU_D], p[MU_S] = contact["friction_dynamic"], contact["friction_static"]
        p[WINDOW] = contact["stick_window_m_per_s"]
        p[K_TOTAL] = float(cb["count"]) * ball_stiffness(cb)
        p[BALL_CLEARANCE] = cb["radial_clearance_m"]
        p[F_L_D_M] = cb["palmgren_f_l"] * cb["pitch_diameter_m"]
        p[VISCOUS] = float(cb["count"]) * 1e-7 * cb["palmgren_f_0"] * d_m_mm ** 3 / 1000.0
        p[NU0] = cb["oil_viscosity_cst"]
        p[SIGN_SPEED] = cb["drag_sign_speed_rad_per_s"]
        p[BRAKE] = rotor.get("brake_torque_n_m", 0.0)
        self.params = p
        self.sin_psi, self.cos_psi = ball_directions(cb)
        self.y0 = initial_state(problem)
        self.sim = sim
        self.weight = (rotor["mass_kg"] + sleeve["mass_kg"]) * p[G]
        self.first_impact_window = problem["metrics"]["first_impact_window_s"]
        self.diverged = (DIVERGED_CLEARANCES * sleeve["race_clearance_m"],
                         DIVERGED_CLEARANCES * buffer["rotor_clearance_m"])

    def atol(self, scale=1.0):
        """The absolute tolerance of each state component, times `scale`."""
        sim = self.sim
        atol = np.empty(N)
        atol[0:6] = sim["atol_position_m"] * scale
        atol[6:8] = sim["atol_angle_rad"] * scale
        atol[8:14] = sim["atol_velocity_m_per_s"] * scale
        atol[14:16] = sim["atol_spin_rad_per_s"] * scale
        return atol

    def run(self, scale=1.0, midpoint=False, race_velocity_factor=1.0):
        """The drop with every tolerance and the step floor times `scale`, as rotordrop's
        `Simulation::scaled`: a dict of its figures and counters, and the wall time (s) of
        the integration. `midpoint` adds the energy account's force evaluation per step;
        `race_velocity_factor` loosens the race velocity's tolerance alone."""
        sim = self.sim
        atol = self.atol(scale)
        atol[RACE_VELOCITY] *= race_velocity_factor
        started = time.perf_counter()
        out = integrate(self.y0, self.params, self.sin_psi, self.cos_psi, sim["rtol"] * scale,
                        atol, min(sim["max_step_s"], 1e-7), sim["max_step_s"],
                        sim["min_step_s"] * scale, sim["max_steps"], sim["duration_s"],
                        self.weight, self.first_impact_window, *self.diverged, midpoint)
        wall = time.perf_counter() - started
        if out[R_STATUS] != 0:
            raise RuntimeError(f"the drop stopped at {out[R_END_TIME]} s: "
                               f"{STATUS[int(out[R_STATUS])]}")
        return {
            "peak_contact_force_n": out[R_PEAK],
            "peak_contact_force_time_s": out[R_PEAK_TIME],
            "first_impact_peak_n": out[R_FIRST_IMPACT_PEAK],
            "max_rotor_radius_m": out[R_MAX_ROTOR_RADIUS],
            "min_rotor_sleeve_gap_m": -out[R_MAX_BUFFER_PENETRATION],
            "steps_accepted": int(out[R_ACCEPTED]),
            "steps_rejected": int(out[R_REJECTED]),
            "rhs_evaluations": int(out[R_RHS]),
            "end_time_s": out[R_END_TIME],
            "race_impulse_n_s": out[R_IMPULSE],
            "wall_time_s": wall,
        }
