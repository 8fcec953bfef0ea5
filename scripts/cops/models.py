"""COPS 3.0 models (Dolan, More & Munson, ANL/MCS-TM-246, 2004) written with Pyomo.

Each function takes the size parameter of the COPS model (number of grid intervals, of
points, or of grid lines) and returns a ConcreteModel with the COPS starting point. The
formulations follow the COPS AMPL models: the same variables, bounds, constraints,
discretisations and initial values; the objective sense is the model's own (Pyomo writes a
maximisation into the .nl file as such).

`MODELS` maps a name to (builder, three sizes); the largest have 1k-40k variables.
"""
import math

import numpy as np
import pyomo.environ as pe

PI = math.pi


def camshape(n):
    """Design of a cam with maximal area: n radii, convexity and curvature limits."""
    r_v, r_max, r_min, alpha = 1.0, 2.0, 1.0, 1.5
    d_theta = 2 * PI / (5 * (n + 1))
    cd = math.cos(d_theta)
    m = pe.ConcreteModel()
    m.I = pe.RangeSet(1, n)
    m.r = pe.Var(m.I, bounds=(r_min, r_max), initialize=(r_min + r_max) / 2)
    r = m.r
    m.area = pe.Objective(expr=(PI * r_v / n) * sum(r[i] for i in m.I), sense=pe.maximize)
    m.convexity = pe.Constraint(
        pe.RangeSet(2, n - 1),
        rule=lambda m, i: -r[i - 1] * r[i] - r[i] * r[i + 1] + 2 * r[i - 1] * r[i + 1] * cd <= 0,
    )
    m.convex_edge1 = pe.Constraint(expr=-r_min * r[1] - r[1] * r[2] + 2 * r_min * r[2] * cd <= 0)
    m.convex_edge2 = pe.Constraint(expr=-r_min ** 2 - r_min * r[1] + 2 * r_min * r[1] * cd <= 0)
    m.convex_edge3 = pe.Constraint(expr=-r_max ** 2 - r_max * r[n] + 2 * r_max * r[n] * cd <= 0)
    m.convex_edge4 = pe.Constraint(
        expr=-r_max * r[n] - r[n] * r[n - 1] + 2 * r_max * r[n - 1] * cd <= 0
    )
    lim = alpha * d_theta
    m.curvature = pe.Constraint(
        pe.RangeSet(1, n - 1), rule=lambda m, i: (-lim, r[i + 1] - r[i], lim)
    )
    m.curvature_edge1 = pe.Constraint(expr=(-lim, r[1] - r_min, lim))
    m.curvature_edge2 = pe.Constraint(expr=(-lim, r_max - r[n], lim))
    return m


def rocket(nh):
    """Goddard rocket: maximal final altitude, free final time, trapezoidal rule."""
    h0, v0, m0, g0 = 1.0, 0.0, 1.0, 1.0
    t_c, h_c, v_c, m_c = 3.5, 500.0, 620.0, 0.6
    c = 0.5 * math.sqrt(g0 * h0)
    m_f = m_c * m0
    d_c = 0.5 * v_c * m0 / g0
    t_max = t_c * g0 * m0
    m = pe.ConcreteModel()
    m.J = pe.RangeSet(0, nh)
    m.K = pe.RangeSet(1, nh)
    m.h = pe.Var(m.J, bounds=(h0, None), initialize=1.0)
    m.v = pe.Var(m.J, bounds=(0, None), initialize=lambda m, i: (i / nh) * (1 - i / nh))
    m.m = pe.Var(m.J, bounds=(m_f, m0), initialize=lambda m, i: (m_f - m0) * (i / nh) + m0)
    m.T = pe.Var(m.J, bounds=(0, t_max), initialize=t_max / 2)
    m.step = pe.Var(bounds=(0, None), initialize=1.0 / nh)
    h, v, mm, T = m.h, m.v, m.m, m.T

    def acc(i):
        drag = d_c * v[i] ** 2 * pe.exp(-h_c * (h[i] - h0) / h0)
        grav = g0 * (h0 / h[i]) ** 2
        return (T[i] - drag - mm[i] * grav) / mm[i]

    m.obj = pe.Objective(expr=h[nh], sense=pe.maximize)
    m.dh = pe.Constraint(m.K, rule=lambda m, i: h[i] == h[i - 1] + 0.5 * m.step * (v[i] + v[i - 1]))
    m.dv = pe.Constraint(
        m.K, rule=lambda m, i: v[i] == v[i - 1] + 0.5 * m.step * (acc(i) + acc(i - 1))
    )
    m.dm = pe.Constraint(
        m.K, rule=lambda m, i: mm[i] == mm[i - 1] - 0.5 * m.step * (T[i] + T[i - 1]) / c
    )
    m.h_ic = pe.Constraint(expr=h[0] == h0)
    m.v_ic = pe.Constraint(expr=v[0] == v0)
    m.m_ic = pe.Constraint(expr=mm[0] == m0)
    m.m_fc = pe.Constraint(expr=mm[nh] == m_f)
    return m


def glider(nh):
    """Hang glider: maximal range in a thermal, free final time, trapezoidal rule."""
    x0, y0, y_f = 0.0, 1000.0, 900.0
    vx0, vx_f, vy0, vy_f = 13.23, 13.23, -1.288, -1.288
    u_c, r0, mass, g = 2.5, 100.0, 100.0, 9.81
    c0, c1, area, rho = 0.034, 0.069662, 14.0, 1.13
    cl_min, cl_max = 0.0, 1.4
    m = pe.ConcreteModel()
    m.J = pe.RangeSet(0, nh)
    m.K = pe.RangeSet(1, nh)
    m.t_f = pe.Var(bounds=(0, None), initialize=1.0)
    m.x = pe.Var(m.J, bounds=(0, None), initialize=lambda m, i: x0 + vx0 * (i / nh))
    m.y = pe.Var(m.J, initialize=lambda m, i: y0 + (i / nh) * (y_f - y0))
    m.vx = pe.Var(m.J, bounds=(0, None), initialize=vx0)
    m.vy = pe.Var(m.J, initialize=vy0)
    m.cL = pe.Var(m.J, bounds=(cl_min, cl_max), initialize=cl_max / 2)
    x, y, vx, vy, cl = m.x, m.y, m.vx, m.vy, m.cL
    step = m.t_f / nh

    def accel(i):
        r = (x[i] / r0 - 2.5) ** 2
        u = u_c * (1 - r) * pe.exp(-r)
        w = vy[i] - u
        v = pe.sqrt(vx[i] ** 2 + w ** 2)
        drag = 0.5 * (c0 + c1 * cl[i] ** 2) * rho * area * v ** 2
        lift = 0.5 * cl[i] * rho * area * v ** 2
        ax = (-lift * (w / v) - drag * (vx[i] / v)) / mass
        ay = (lift * (vx[i] / v) - drag * (w / v)) / mass - g
        return ax, ay

    acc = {i: accel(i) for i in range(nh + 1)}
    m.obj = pe.Objective(expr=x[nh], sense=pe.maximize)
    m.x_eqn = pe.Constraint(m.K, rule=lambda m, j: x[j] == x[j - 1] + 0.5 * step * (vx[j] + vx[j - 1]))
    m.y_eqn = pe.Constraint(m.K, rule=lambda m, j: y[j] == y[j - 1] + 0.5 * step * (vy[j] + vy[j - 1]))
    m.vx_eqn = pe.Constraint(
        m.K, rule=lambda m, j: vx[j] == vx[j - 1] + 0.5 * step * (acc[j][0] + acc[j - 1][0])
    )
    m.vy_eqn = pe.Constraint(
        m.K, rule=lambda m, j: vy[j] == vy[j - 1] + 0.5 * step * (acc[j][1] + acc[j - 1][1])
    )
    m.bc = pe.ConstraintList()
    for e in (x[0] == x0, y[0] == y0, y[nh] == y_f, vx[0] == vx0, vx[nh] == vx_f,
              vy[0] == vy0, vy[nh] == vy_f):
        m.bc.add(e)
    return m


def elec(npts):
    """Thomson problem: npts electrons on the unit sphere with minimal Coulomb potential."""
    rng = np.random.default_rng(12345)
    theta = 2 * PI * rng.random(npts)
    phi = PI * rng.random(npts)
    m = pe.ConcreteModel()
    m.I = pe.RangeSet(0, npts - 1)
    m.x = pe.Var(m.I, initialize=lambda m, i: math.cos(theta[i]) * math.sin(phi[i]))
    m.y = pe.Var(m.I, initialize=lambda m, i: math.sin(theta[i]) * math.sin(phi[i]))
    m.z = pe.Var(m.I, initialize=lambda m, i: math.cos(phi[i]))
    x, y, z = m.x, m.y, m.z
    m.potential = pe.Objective(
        expr=sum(
            1 / pe.sqrt((x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2 + (z[i] - z[j]) ** 2)
            for i in range(npts - 1)
            for j in range(i + 1, npts)
        )
    )
    m.ball = pe.Constraint(m.I, rule=lambda m, i: x[i] ** 2 + y[i] ** 2 + z[i] ** 2 == 1)
    return m


def polygon(nv):
    """Largest small polygon: nv vertices in polar coordinates, diameter at most 1."""
    m = pe.ConcreteModel()
    m.I = pe.RangeSet(1, nv)
    m.r = pe.Var(m.I, bounds=(0, 1), initialize=lambda m, i: 4 * i * (nv + 1 - i) / (nv + 1) ** 2)
    m.theta = pe.Var(m.I, bounds=(0, PI), initialize=lambda m, i: PI * i / nv)
    r, th = m.r, m.theta
    m.area = pe.Objective(
        expr=0.5 * sum(r[i + 1] * r[i] * pe.sin(th[i + 1] - th[i]) for i in range(1, nv)),
        sense=pe.maximize,
    )
    pairs = [(i, j) for i in range(1, nv) for j in range(i + 1, nv + 1)]
    m.distance = pe.Constraint(
        pairs,
        rule=lambda m, i, j: r[i] ** 2 + r[j] ** 2 - 2 * r[i] * r[j] * pe.cos(th[i] - th[j]) <= 1,
    )
    m.ordered = pe.Constraint(pe.RangeSet(1, nv - 1), rule=lambda m, i: th[i + 1] - th[i] >= 0)
    m.fix_theta = pe.Constraint(expr=th[nv] == PI)
    m.fix_r = pe.Constraint(expr=r[nv] == 0)
    return m


def _grid(nx, ny, lb, ub, init):
    """Variables v[i, j] on the interior points of an (nx+2) x (ny+2) grid."""
    m = pe.ConcreteModel()
    m.P = pe.Set(initialize=[(i, j) for i in range(1, nx + 1) for j in range(1, ny + 1)])
    m.v = pe.Var(m.P, bounds=lambda m, i, j: (lb(i, j), ub(i, j)), initialize=lambda m, i, j: init(i, j))
    return m


def torsion(nx):
    """Elastic-plastic torsion (MINPACK-2): piecewise-linear finite elements, c = 5."""
    ny = nx
    c = 5.0
    hx, hy = 1.0 / (nx + 1), 1.0 / (ny + 1)
    area = 0.5 * hx * hy

    def dist(i, j):
        return min(min(i, nx - i + 1) * hx, min(j, ny - j + 1) * hy)

    m = _grid(nx, ny, lambda i, j: -dist(i, j), dist, dist)

    def v(i, j):
        return m.v[i, j] if 1 <= i <= nx and 1 <= j <= ny else 0.0

    def tri(i, j, di, dj):
        a = (v(i + di, j) - v(i, j)) / hx
        b = (v(i, j + dj) - v(i, j)) / hy
        return a * a + b * b

    quad = sum(tri(i, j, 1, 1) for i in range(nx + 1) for j in range(ny + 1)) + sum(
        tri(i, j, -1, -1) for i in range(1, nx + 2) for j in range(1, ny + 2)
    )
    lin = sum(m.v[p] for p in m.P)
    m.obj = pe.Objective(expr=0.5 * area * quad - c * hx * hy * lin)
    return m


def bearing(nx):
    """Pressure distribution in a journal bearing (MINPACK-2), b = 10, e = 0.1."""
    ny = nx
    b, e = 10.0, 0.1
    hx, hy = 2 * PI / (nx + 1), 2 * b / (ny + 1)
    m = _grid(nx, ny, lambda i, j: 0.0, lambda i, j: None, lambda i, j: max(math.sin(i * hx), 0.0))
    wq = [(1 + e * math.cos(i * hx)) ** 3 for i in range(nx + 2)]

    def v(i, j):
        return m.v[i, j] if 1 <= i <= nx and 1 <= j <= ny else 0.0

    def grad2(i, j, di, dj):
        a = (v(i + di, j) - v(i, j)) / hx
        bb = (v(i, j + dj) - v(i, j)) / hy
        return a * a + bb * bb

    lower = sum((wq[i] + 2 * wq[i + 1]) * grad2(i, j, 1, 1) for i in range(nx + 1) for j in range(ny + 1))
    upper = sum(
        (2 * wq[i] + wq[i - 1]) * grad2(i, j, -1, -1) for i in range(1, nx + 2) for j in range(1, ny + 2)
    )
    lin = sum(e * math.sin(i * hx) * m.v[i, j] for (i, j) in m.P)
    m.obj = pe.Objective(expr=0.5 * (hx * hy / 6) * (lower + upper) - hx * hy * lin)
    return m


def minsurf(nx):
    """Minimal surface with an obstacle: boundary 1 - (2x - 1)^2 on two sides, v >= 1 on the
    central square [0.25, 0.75]^2."""
    ny = nx
    hx, hy = 1.0 / (nx + 1), 1.0 / (ny + 1)
    area = 0.5 * hx * hy

    def bnd(i, j):
        if j in (0, ny + 1):
            return 1 - (2 * i * hx - 1) ** 2
        return 0.0

    def obstacle(i, j):
        inside = 0.25 <= i * hx <= 0.75 and 0.25 <= j * hy <= 0.75
        return 1.0 if inside else None

    def init(i, j):
        return max(1 - (2 * i * hx - 1) ** 2, obstacle(i, j) or 0.0)

    m = _grid(nx, ny, obstacle, lambda i, j: None, init)

    def v(i, j):
        return m.v[i, j] if 1 <= i <= nx and 1 <= j <= ny else bnd(i, j)

    def tri(i, j, di, dj):
        a = (v(i + di, j) - v(i, j)) / hx
        b = (v(i, j + dj) - v(i, j)) / hy
        return pe.sqrt(1 + a * a + b * b)

    s = sum(tri(i, j, 1, 1) for i in range(nx + 1) for j in range(ny + 1)) + sum(
        tri(i, j, -1, -1) for i in range(1, nx + 2) for j in range(1, ny + 2)
    )
    m.obj = pe.Objective(expr=area * s)
    return m


def steering(nh):
    """Particle steering: minimal time to a line with a given speed, trapezoidal rule."""
    a = 100.0
    m = pe.ConcreteModel()
    m.J = pe.RangeSet(0, nh)
    m.K = pe.RangeSet(1, nh)
    m.u = pe.Var(m.J, bounds=(-PI / 2, PI / 2), initialize=0.0)
    m.x1 = pe.Var(m.J, initialize=0.0)
    m.x2 = pe.Var(m.J, initialize=lambda m, i: 5.0 * i / nh)
    m.x3 = pe.Var(m.J, initialize=lambda m, i: 45.0 * i / nh)
    m.x4 = pe.Var(m.J, initialize=0.0)
    m.tf = pe.Var(bounds=(0, None), initialize=1.0)
    u, x1, x2, x3, x4 = m.u, m.x1, m.x2, m.x3, m.x4
    h = m.tf / nh
    m.obj = pe.Objective(expr=m.tf)
    m.d1 = pe.Constraint(m.K, rule=lambda m, i: x1[i] == x1[i - 1] + 0.5 * h * (x3[i] + x3[i - 1]))
    m.d2 = pe.Constraint(m.K, rule=lambda m, i: x2[i] == x2[i - 1] + 0.5 * h * (x4[i] + x4[i - 1]))
    m.d3 = pe.Constraint(
        m.K, rule=lambda m, i: x3[i] == x3[i - 1] + 0.5 * h * a * (pe.cos(u[i]) + pe.cos(u[i - 1]))
    )
    m.d4 = pe.Constraint(
        m.K, rule=lambda m, i: x4[i] == x4[i - 1] + 0.5 * h * a * (pe.sin(u[i]) + pe.sin(u[i - 1]))
    )
    m.bc = pe.ConstraintList()
    for e in (x1[0] == 0, x2[0] == 0, x3[0] == 0, x4[0] == 0, x2[nh] == 5, x3[nh] == 45, x4[nh] == 0):
        m.bc.add(e)
    return m


def catmix(nh):
    """Catalyst mixing in a tubular plug-flow reactor: bang-singular-bang control."""
    tf = 1.0
    h = tf / nh
    m = pe.ConcreteModel()
    m.J = pe.RangeSet(0, nh)
    m.K = pe.RangeSet(1, nh)
    m.u = pe.Var(m.J, bounds=(0, 1), initialize=0.0)
    m.x1 = pe.Var(m.J, initialize=1.0)
    m.x2 = pe.Var(m.J, initialize=0.0)
    u, x1, x2 = m.u, m.x1, m.x2
    m.obj = pe.Objective(expr=-1 + x1[nh] + x2[nh])

    def f1(i):
        return u[i] * (10 * x2[i] - x1[i])

    def f2(i):
        return u[i] * (x1[i] - 10 * x2[i]) - (1 - u[i]) * x2[i]

    m.ode1 = pe.Constraint(m.K, rule=lambda m, i: x1[i] == x1[i - 1] + 0.5 * h * (f1(i) + f1(i - 1)))
    m.ode2 = pe.Constraint(m.K, rule=lambda m, i: x2[i] == x2[i - 1] + 0.5 * h * (f2(i) + f2(i - 1)))
    m.x1_ic = pe.Constraint(expr=x1[0] == 1)
    m.x2_ic = pe.Constraint(expr=x2[0] == 0)
    return m


def robot(nh):
    """Robot arm: minimal-time rotation of a three-link arm, trapezoidal rule."""
    length = 5.0
    m = pe.ConcreteModel()
    m.J = pe.RangeSet(0, nh)
    m.K = pe.RangeSet(1, nh)
    m.rho = pe.Var(m.J, bounds=(0, length), initialize=4.5)
    m.the = pe.Var(m.J, bounds=(-PI, PI), initialize=lambda m, i: 2 * PI / 3 * (i / nh) ** 2)
    m.phi = pe.Var(m.J, bounds=(0, PI), initialize=PI / 4)
    m.rho_dot = pe.Var(m.J, initialize=0.0)
    m.the_dot = pe.Var(m.J, initialize=lambda m, i: 4 * PI / 3 * (i / nh))
    m.phi_dot = pe.Var(m.J, initialize=0.0)
    m.u_rho = pe.Var(m.J, bounds=(-1, 1), initialize=0.0)
    m.u_the = pe.Var(m.J, bounds=(-1, 1), initialize=0.0)
    m.u_phi = pe.Var(m.J, bounds=(-1, 1), initialize=0.0)
    m.tf = pe.Var(bounds=(0, None), initialize=1.0)
    step = m.tf / nh

    def i_the(i):
        return ((length - m.rho[i]) ** 3 + m.rho[i] ** 3) * pe.sin(m.phi[i]) ** 2 / 3

    def i_phi(i):
        return ((length - m.rho[i]) ** 3 + m.rho[i] ** 3) / 3

    def trap(x, dx):
        return lambda m, j: x[j] == x[j - 1] + 0.5 * step * (dx(j) + dx(j - 1))

    m.obj = pe.Objective(expr=m.tf)
    m.rho_eqn = pe.Constraint(m.K, rule=trap(m.rho, lambda j: m.rho_dot[j]))
    m.the_eqn = pe.Constraint(m.K, rule=trap(m.the, lambda j: m.the_dot[j]))
    m.phi_eqn = pe.Constraint(m.K, rule=trap(m.phi, lambda j: m.phi_dot[j]))
    m.u_rho_eqn = pe.Constraint(m.K, rule=trap(m.rho_dot, lambda j: m.u_rho[j] / length))
    m.u_the_eqn = pe.Constraint(m.K, rule=trap(m.the_dot, lambda j: m.u_the[j] / i_the(j)))
    m.u_phi_eqn = pe.Constraint(m.K, rule=trap(m.phi_dot, lambda j: m.u_phi[j] / i_phi(j)))
    m.bc = pe.ConstraintList()
    for e in (m.rho[0] == 4.5, m.rho[nh] == 4.5, m.the[0] == 0, m.the[nh] == 2 * PI / 3,
              m.phi[0] == PI / 4, m.phi[nh] == PI / 4):
        m.bc.add(e)
    for d in (m.rho_dot, m.the_dot, m.phi_dot):
        m.bc.add(d[0] == 0)
        m.bc.add(d[nh] == 0)
    return m


MODELS = {
    "camshape": (camshape, [1000, 2000, 4000]),
    "rocket": (rocket, [400, 800, 1600]),
    "glider": (glider, [50, 100, 200]),
    "elec": (elec, [50, 100, 200]),
    "polygon": (polygon, [25, 50, 100]),
    "torsion": (torsion, [50, 100, 200]),
    "bearing": (bearing, [50, 100, 200]),
    "minsurf": (minsurf, [50, 75, 100]),
    "steering": (steering, [800, 1600, 3200]),
    "catmix": (catmix, [800, 1600, 3200]),
    "robot": (robot, [400, 800, 1600]),
}
