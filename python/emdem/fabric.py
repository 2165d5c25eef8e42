"""Contact fabric from snapshots: the directions of contact branches and their rose diagram
in vertical planes (thesis Fig. 5.10), with a per-bin mean of any per-contact value (such as
the branch current)."""
import numpy as np


def branch_directions(snapshot):
    """Unit vectors along the lines of a contacts_*.vtp or branches_*.vtp snapshot (from each
    line's first point to its second; across a periodic boundary the second point is the
    image, so the direction is the contact normal). Returns an (m, 3) array."""
    p = np.asarray(snapshot["points"], dtype=float)
    lines = np.asarray(snapshot["lines"])
    d = p[lines[:, 1]] - p[lines[:, 0]]
    return d / np.linalg.norm(d, axis=1)[:, None]


def rose(directions, bins=36, values=None, planes=("xz", "yz")):
    """The orientation density of sign-free directions (axes) in vertical planes.

    Each direction is projected on each vertical plane of `planes` ("xz": angle atan2(z, x),
    "yz": atan2(z, y); 90 degrees is vertical) and counted at that angle and the opposite one,
    each plane with equal weight, so an isotropic set gives a uniform density (a sample
    symmetric about z reads the same in both planes). Returns (centres, density, mean):
    the bin centres in radians over [0, 2 pi), the density count / (total x bin width) in 1/rad
    (it integrates to 1 over the circle), and with `values` (one per direction) their mean in
    each bin (nan where a bin is empty), else None."""
    d = np.asarray(directions, dtype=float)
    axes = {"x": 0, "y": 1, "z": 2}
    width = 2 * np.pi / bins
    counts = np.zeros(bins)
    sums = np.zeros(bins)
    for plane in planes:
        h, v = axes[plane[0]], axes[plane[1]]
        ang = np.arctan2(d[:, v], d[:, h])
        for a in (ang, ang + np.pi):  # the axis both ways
            k = np.floor(np.mod(a, 2 * np.pi) / width).astype(int) % bins
            counts += np.bincount(k, minlength=bins)
            if values is not None:
                sums += np.bincount(k, weights=np.asarray(values, dtype=float), minlength=bins)
    centres = (np.arange(bins) + 0.5) * width
    total = counts.sum()
    density = counts / (total * width) if total > 0 else counts
    mean = None
    if values is not None:
        with np.errstate(invalid="ignore", divide="ignore"):
            mean = np.where(counts > 0, sums / np.maximum(counts, 1), np.nan)
    return centres, density, mean


def branch_ends(particles, snapshot):
    """The particle slots at the two ends of each line of a contacts_*.vtp or branches_*.vtp
    snapshot, from the particles_*.vtp of the same step (a line's ends are written as the
    particles' points are): -1 where an end is no particle's centre (a periodic image, or the
    point where a particle meets a wall). Returns two int arrays, one value per line."""
    slot = {tuple(v): k for k, v in enumerate(np.asarray(particles["points"]).tolist())}
    p = np.asarray(snapshot["points"]).tolist()
    lines = np.asarray(snapshot["lines"]).reshape(-1, 2)
    ends = np.array([[slot.get(tuple(p[i]), -1) for i in line] for line in lines], dtype=int).reshape(-1, 2)
    return ends[:, 0], ends[:, 1]


def overlaps(particles, contacts):
    """Each contact branch's overlap r_a + r_b - |branch| over the smaller radius, from a
    particles_*.vtp and the contacts_*.vtp of the same step (its lines' ends are particle
    centres, or a centre and its periodic image). Returns an array, one value per branch."""
    r = np.asarray(particles["radius"], dtype=float)
    a, b = branch_ends(particles, contacts)
    p = np.asarray(contacts["points"])
    lines = np.asarray(contacts["lines"])
    length = np.linalg.norm(p[lines[:, 1]].astype(float) - p[lines[:, 0]].astype(float), axis=1)
    if np.any(a < 0) or np.any(b < 0):
        raise ValueError("a branch ends at a periodic image; give its radii another way")
    return (r[a] + r[b] - length) / np.minimum(r[a], r[b])
