"""Small generated meshes for the tests (numpy only)."""
import numpy as np


def planar_grid(nx=6, ny=4, width=3.0, height=2.0, jitter=0.15, seed=1):
    """nx x ny quads split into CCW triangles; interior vertices moved by up to jitter * cell size."""
    xs, ys = np.meshgrid(np.linspace(0, width, nx + 1), np.linspace(0, height, ny + 1), indexing="xy")
    V = np.column_stack([xs.ravel(), ys.ravel()])
    rng = np.random.default_rng(seed)
    interior = (V[:, 0] > 0) & (V[:, 0] < width) & (V[:, 1] > 0) & (V[:, 1] < height)
    cell = min(width / nx, height / ny)
    V[interior] += rng.uniform(-jitter, jitter, size=(interior.sum(), 2)) * cell
    F = []
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            b, c, d = a + 1, a + nx + 1, a + nx + 2
            F += [[a, b, d], [a, d, c]]
    return V, np.array(F, dtype=np.int64)


def curved_patch(nx=6, ny=6):
    """A saddle z = 0.2 (x^2 - y^2) over [-1, 1]^2: a disk-topology surface in 3D."""
    V2, F = planar_grid(nx, ny, 2.0, 2.0, jitter=0.0)
    V2 -= 1.0
    return np.column_stack([V2, 0.2 * (V2[:, 0] ** 2 - V2[:, 1] ** 2)]), F
