"""How much the hull girder's flexure changes the bow's rise and the pitch (docs/model.md).

The paper names the flexure of the hull as one reason its pitch exceeds the
ship's. Estimate: Shirase II as a uniform free-free Euler-Bernoulli beam of
length L on the buoyancy foundation k = rho_w g b (b the mean waterline
breadth), loaded by the bow's vertical force F at the stem, quasi-statically
(the max pitch comes at the end of the slide-up). Solved by finite
differences (minimising the beam's energy) and compared with the rigid
ship's heave and pitch on the same foundation: bow rise 4 F / (k L), slope
6 F / (k L^2). EI is not published; an icebreaker's midship section of
100-400 m^4 of steel gives the range scanned.
"""

import numpy as np

LENGTH, NODES = 126.0, 1261            # m (Table 1), grid points
FOUNDATION = 1010.0 * 9.8 * 28.0 * 0.8   # N/m^2: rho_w g times the mean waterline breadth
LOAD = 25e6                            # N at the stem: the bow's load for 2.6 deg (docs/model.md)


def deflection(bending_stiffness):
    """Deflection (m) along the beam under LOAD at x = LENGTH, for EI in N m^2."""
    x = np.linspace(0.0, LENGTH, NODES)
    h = x[1] - x[0]
    curvature = np.zeros((NODES - 2, NODES))
    for i in range(NODES - 2):
        curvature[i, i:i + 3] = (1.0, -2.0, 1.0)
    curvature /= h ** 2
    weights = np.full(NODES, h)
    weights[[0, -1]] = h / 2
    stiffness = bending_stiffness * h * curvature.T @ curvature + np.diag(FOUNDATION * weights)
    force = np.zeros(NODES)
    force[-1] = LOAD
    return np.linalg.solve(stiffness, force), h


def main():
    rise = 4.0 * LOAD / (FOUNDATION * LENGTH)
    slope = 6.0 * LOAD / (FOUNDATION * LENGTH ** 2)
    print(f'rigid ship: bow rise {rise:.3f} m, pitch {np.degrees(slope):.3f} deg')
    for bending_stiffness in (2e13, 4e13, 8e13):
        w, h = deflection(bending_stiffness)
        mid = NODES // 2
        pitch = (w[mid + 1] - w[mid - 1]) / (2 * h)
        print(f'EI {bending_stiffness:.0e} N m^2: bow rise {w[-1]:.3f} m '
              f'({w[-1] - rise:+.3f} m by bending), pitch amidships {np.degrees(pitch):.3f} deg '
              f'({np.degrees(pitch - slope):+.4f} deg)')


if __name__ == '__main__':
    main()
