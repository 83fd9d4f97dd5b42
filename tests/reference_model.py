"""An independent implementation of the shake vehicle model, numpy only.

Written from docs/theory.md and docs/model-file.md alone (not from shake's
element code), so that the reference numbers of tests/data/reference.json can
be reproduced by a second implementation. The model is a plain dict with the
model file's fields (``shake.Model.example(name).to_dict()`` is such a dict).

Physics: frames are the VCS (X rearward, Y right, Z up); a point ``p`` of a
rigid body moves by ``u = t + theta x (p - cog)``, the body with its x, y and
rz held at zero. Each element has local coordinates ``s = B q + G z_h`` and
local stiffness ``k``, damping ``c`` and mass ``m``; summing over elements,

    K = sum B^T k B,  C = sum B^T c B,  M = sum B^T m B,
    K_u = -sum B^T k G,  C_u = -sum B^T c G,

and per frequency ``(K - w^2 M + j w C) X = K_u + j w C_u``. DOF order:
powertrain x, y, z, rx, ry, rz; body z, rx, ry; one z per wheel; one fluid
DOF per hydraulic mount (file order).

Invariant: M, C, K are symmetric and a static unit heave of every road input
moves every vertical DOF (powertrain.z, body.z, wheel.*.z) by one and every
other DOF by zero, since a rigid translation strains no element.
"""

from __future__ import annotations

import numpy as np

POWERTRAIN = slice(0, 6)
BODY_Z, BODY_RX, BODY_RY = 6, 7, 8
FIRST_WHEEL = 9
GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0


class Matrices:
    """The assembled system: M, K, C (n x n), K_u, C_u (n x n_wheels), DOF names."""

    def __init__(self, n_dof: int, n_wheels: int):
        self.M = np.zeros((n_dof, n_dof))
        self.K = np.zeros((n_dof, n_dof))
        self.C = np.zeros((n_dof, n_dof))
        self.K_u = np.zeros((n_dof, n_wheels))
        self.C_u = np.zeros((n_dof, n_wheels))
        self.dof_names: list = []

    def add_element(self, B, k=None, c=None, m=None, G=None):
        """Add one element given its local stiffness k, damping c, mass m (square,
        symmetric) and its maps s = B q + G z_h."""
        B = np.atleast_2d(np.asarray(B, dtype=float))
        n_local = B.shape[0]
        zero = np.zeros((n_local, n_local))
        k = zero if k is None else np.atleast_2d(np.asarray(k, dtype=float))
        c = zero if c is None else np.atleast_2d(np.asarray(c, dtype=float))
        m = zero if m is None else np.atleast_2d(np.asarray(m, dtype=float))
        self.K += B.T @ k @ B
        self.C += B.T @ c @ B
        self.M += B.T @ m @ B
        if G is not None:
            G = np.atleast_2d(np.asarray(G, dtype=float))
            self.K_u -= B.T @ k @ G
            self.C_u -= B.T @ c @ G


def cross_matrix(r) -> np.ndarray:
    """[r]x, with [r]x a = r x a."""
    x, y, z = r
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def powertrain_point(model: dict, p, n_dof: int) -> np.ndarray:
    """3 x n_dof map q -> VCS displacement of the powertrain point p: [I | -[r]x]."""
    r = np.asarray(p, dtype=float) - np.asarray(model["powertrain"]["cog"], dtype=float)
    P = np.zeros((3, n_dof))
    P[:, 0:3] = np.eye(3)
    P[:, 3:6] = -cross_matrix(r)
    return P


def body_point(model: dict, p, n_dof: int) -> np.ndarray:
    """3 x n_dof map q -> VCS displacement of the body point p (body x, y, rz held at zero)."""
    rx, ry, rz = np.asarray(p, dtype=float) - np.asarray(model["body"]["cog"], dtype=float)
    P = np.zeros((3, n_dof))
    P[0, BODY_RY] = rz  # u_x = theta_y r_z
    P[1, BODY_RX] = -rz  # u_y = -theta_x r_z
    P[2, BODY_Z] = 1.0  # u_z = z_b + theta_x r_y - theta_y r_x
    P[2, BODY_RX] = ry
    P[2, BODY_RY] = -rx
    return P


def mount_axes(mount: dict) -> np.ndarray:
    """R = [u v w] (axes as columns): u, w normalised, u made orthogonal to w, v = w x u."""
    axes = mount.get("axes") or {"u": [1.0, 0.0, 0.0], "w": [0.0, 0.0, 1.0]}
    u = np.asarray(axes["u"], dtype=float)
    w = np.asarray(axes["w"], dtype=float)
    u = u / np.linalg.norm(u)
    w = w / np.linalg.norm(w)
    u = u - (u @ w) * w
    u = u / np.linalg.norm(u)
    v = np.cross(w, u)
    return np.column_stack([u, v, w])


def dof_layout(model: dict):
    """DOF names in the contract order and the index of each hydraulic mount's fluid DOF."""
    names = ["powertrain." + a for a in ("x", "y", "z", "rx", "ry", "rz")]
    names += ["body.z", "body.rx", "body.ry"]
    names += ["wheel.%s.z" % w["name"] for w in model["wheels"]]
    fluid_index = {}
    for mount in model["mounts"]:
        if mount.get("hydraulic"):
            fluid_index[mount["name"]] = len(names)
            names.append("mount.%s.fluid" % mount["name"])
    return names, fluid_index


def assemble(model: dict) -> Matrices:
    """M, K, C, K_u, C_u of the model, as docs/theory.md defines each element."""
    names, fluid_index = dof_layout(model)
    n, n_wheels = len(names), len(model["wheels"])
    system = Matrices(n, n_wheels)
    system.dof_names = names

    # Body: T = 1/2 (m_b zdot^2 + J_x thetadot_x^2 + J_y thetadot_y^2).
    body = model["body"]
    B = np.zeros((3, n))
    B[0, BODY_Z], B[1, BODY_RX], B[2, BODY_RY] = 1.0, 1.0, 1.0
    system.add_element(B, m=np.diag([body["mass"], body["roll_inertia"], body["pitch_inertia"]]))

    # Powertrain: diag(m, m, m) (+) I, products of inertia entering as -Ixy etc.
    pt = model["powertrain"]
    i = pt["inertia"]
    ixy, iyz, izx = i.get("ixy", 0.0), i.get("iyz", 0.0), i.get("izx", 0.0)
    inertia = np.array([[i["ixx"], -ixy, -izx], [-ixy, i["iyy"], -iyz], [-izx, -iyz, i["izz"]]])
    mass = np.zeros((6, 6))
    mass[0:3, 0:3] = pt["mass"] * np.eye(3)
    mass[3:6, 3:6] = inertia
    B = np.zeros((6, n))
    B[:, POWERTRAIN] = np.eye(6)
    system.add_element(B, m=mass)

    # Mounts: s = R^T (u_powertrain(p) - u_body(p)), plus the fluid DOF of a hydraulic mount.
    for mount in model["mounts"]:
        R = mount_axes(mount)
        p = mount["position"]
        B_rubber = R.T @ (powertrain_point(model, p, n) - body_point(model, p, n))
        k_rubber = np.asarray(mount["stiffness"], dtype=float)
        c_rubber = np.asarray(mount.get("damping") or [0.0, 0.0, 0.0], dtype=float)
        hem = mount.get("hydraulic")
        if not hem:
            system.add_element(B_rubber, k=np.diag(k_rubber), c=np.diag(c_rubber))
            continue
        a = hem["track_area"] / hem["piston_area"]
        k1 = hem["piston_area"] ** 2 / hem["upper_compliance"]
        k2 = hem["piston_area"] ** 2 / hem["lower_compliance"]
        B = np.zeros((4, n))
        B[0:3] = B_rubber
        B[3, fluid_index[mount["name"]]] = 1.0
        # V = V_rubber + 1/2 k1 (s_w - a x_f)^2 + 1/2 k2 (a x_f)^2
        chamber = np.array([0.0, 0.0, 1.0, -a])
        k = np.diag(np.append(k_rubber, 0.0)) + k1 * np.outer(chamber, chamber)
        k[3, 3] += k2 * a**2
        c = np.diag(np.append(c_rubber, hem["track_damping"]))
        m = np.diag([0.0, 0.0, 0.0, hem["track_mass"]])
        system.add_element(B, k=k, c=c, m=m)

    # Wheels: unsprung mass, suspension (body point above the wheel to the mass), tire (to the road).
    for j, wheel in enumerate(model["wheels"]):
        wheel_dof = FIRST_WHEEL + j
        B = np.zeros((1, n))
        B[0, wheel_dof] = 1.0
        system.add_element(B, m=[[wheel["unsprung_mass"]]])

        x_w, y_w = wheel["position"]
        B = body_point(model, [x_w, y_w, 0.0], n)[2:3].copy()  # z_body(x_w, y_w), independent of z
        B[0, wheel_dof] = -1.0
        susp = wheel["suspension"]
        system.add_element(B, k=[[susp["stiffness"]]], c=[[susp.get("damping", 0.0)]])

        B = np.zeros((1, n))
        B[0, wheel_dof] = 1.0
        G = np.zeros((1, n_wheels))
        G[0, j] = -1.0  # s = z_u - z_h
        tire = wheel["tire"]
        system.add_element(B, k=[[tire["stiffness"]]], c=[[tire.get("damping", 0.0)]], G=G)
    return system


def natural_frequencies_hz(model: dict) -> np.ndarray:
    """Undamped natural frequencies, sqrt(eig(M^-1 K)) / (2 pi), ascending."""
    system = assemble(model)
    w2 = np.linalg.eigvals(np.linalg.solve(system.M, system.K))
    assert np.max(np.abs(w2.imag)) <= 1e-9 * np.max(np.abs(w2.real))
    return np.sort(np.sqrt(np.maximum(w2.real, 0.0))) / (2.0 * np.pi)


def response(system: Matrices, frequency_hz: float) -> np.ndarray:
    """X (n_dof x n_wheels) solving (K - w^2 M + j w C) X = K_u + j w C_u."""
    w = 2.0 * np.pi * frequency_hz
    dynamic_stiffness = system.K - w**2 * system.M + 1j * w * system.C
    return np.linalg.solve(dynamic_stiffness, system.K_u + 1j * w * system.C_u)


def seat_track_frf(model: dict, frequencies_hz, seat: str, system: Matrices | None = None) -> np.ndarray:
    """Complex seat-track vertical acceleration per unit road displacement,
    (n_frequencies x n_wheels): A_z + A_rx (y - y_b) - A_ry (x - x_b), A = -w^2 X."""
    system = assemble(model) if system is None else system
    x, y = next(s["position"] for s in model["seat_tracks"] if s["name"] == seat)
    x_b, y_b = model["body"]["cog"][0], model["body"]["cog"][1]
    seat_row = np.zeros(len(system.dof_names))
    seat_row[BODY_Z], seat_row[BODY_RX], seat_row[BODY_RY] = 1.0, y - y_b, -(x - x_b)
    out = []
    for f in np.atleast_1d(np.asarray(frequencies_hz, dtype=float)):
        w = 2.0 * np.pi * f
        out.append(seat_row @ (-(w**2) * response(system, f)))
    return np.array(out)


def seat_track_peak(model: dict, seat: str, wheel: str, band_hz, grid_step_hz: float = 0.01,
                    tolerance_hz: float = 1e-9):
    """(frequency_hz, magnitude) of the largest |seat-track FRF| for one wheel's input
    in band_hz: the grid maximum, then golden-section search on |H| between its
    neighbours down to tolerance_hz."""
    system = assemble(model)
    j = [w["name"] for w in model["wheels"]].index(wheel)

    def magnitude(f: float) -> float:
        return float(abs(seat_track_frf(model, [f], seat, system)[0, j]))

    lo, hi = float(band_hz[0]), float(band_hz[1])
    grid = np.linspace(lo, hi, int(round((hi - lo) / grid_step_hz)) + 1)
    values = np.abs(seat_track_frf(model, grid, seat, system)[:, j])
    k = int(np.argmax(values))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    c, d = b - GOLDEN * (b - a), a + GOLDEN * (b - a)
    fc, fd = magnitude(c), magnitude(d)
    while b - a > tolerance_hz:
        if fc > fd:
            b, d, fd = d, c, fc
            c = b - GOLDEN * (b - a)
            fc = magnitude(c)
        else:
            a, c, fc = c, d, fd
            d = a + GOLDEN * (b - a)
            fd = magnitude(d)
    f_peak = 0.5 * (a + b)
    candidates = [(magnitude(f_peak), f_peak), (values[k], grid[k])]
    best_magnitude, best_f = max(candidates)
    return best_f, best_magnitude
