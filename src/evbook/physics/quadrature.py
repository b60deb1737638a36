"""Gauss-Kronrod quadrature rules and interval cutting for the vectorised integrals of
:mod:`evbook.physics.powertrain` (t = integral dV / a(V)) and :mod:`evbook.physics.powertrain_run`.

Reference: R. Piessens et al., *QUADPACK*, Springer, 1983 (the qk7 and qk15 nodes and weights).
"""

from __future__ import annotations

import numpy as np


def _kronrod_rule(nodes, kronrod_weights, gauss_weights):
    """A Gauss-Kronrod pair on [-1, 1] from the non-negative half: (nodes,
    Kronrod weights, weights of the embedded Gauss rule on the odd-indexed
    nodes, zero elsewhere)."""
    nodes, kronrod_weights = np.asarray(nodes), np.asarray(kronrod_weights)
    gauss = np.zeros(2 * len(nodes) - 1)
    gauss[1::2] = np.concatenate([gauss_weights[:-1], gauss_weights[::-1]])
    return (np.concatenate([-nodes[:-1], nodes[::-1]]),
            np.concatenate([kronrod_weights[:-1], kronrod_weights[::-1]]), gauss)


#: Gauss-Kronrod pairs (QUADPACK qk7 and qk15), nodes from 1 to 0 with their weights.
RULES = {
    # 7-point Kronrod (exact to degree 11) around 3-point Gauss (degree 5)
    "gk7": _kronrod_rule(
        [0.960491268708020283423507092629080, 0.774596669241483377035853079956480,
         0.434243749346802558002071502844628, 0.0],
        [0.104656226026467265193823857192073, 0.268488089868333440728569280666710,
         0.401397414775962222905051818618432, 0.450916538658474142345110087045571],
        [5.0 / 9.0, 8.0 / 9.0]),
    # 15-point Kronrod (degree 22) around 7-point Gauss (degree 13)
    "gk15": _kronrod_rule(
        [0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
         0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
         0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
         0.207784955007898467600689403773245, 0.0],
        [0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
         0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
         0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
         0.204432940075298892414161999234649, 0.209482141084727828012999174891714],
        [0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
         0.381830050505118944950369775488975, 0.417959183673469387755102040816327]),
}


def cut_intervals(point, lo, hi, row, cut):
    """The intervals [lo, hi] split at the speeds ``cut``; cut k lies inside interval
    ``row[k]``, and ``row`` is sorted, with the cuts of one interval increasing.

    Returns (point, lo, hi) of the pieces, in the same order."""
    counts = np.bincount(row, minlength=point.size)
    start = np.cumsum(counts + 1) - (counts + 1)            # first piece of each interval
    size = point.size + row.size
    piece_lo = np.empty(size)
    piece_lo[start] = lo
    rank = np.arange(row.size) - (np.cumsum(counts) - counts)[row]
    piece_lo[start[row] + 1 + rank] = cut
    piece_hi = np.empty(size)
    piece_hi[:-1] = piece_lo[1:]
    piece_hi[start + counts] = hi                           # the last piece of each interval
    piece_point = np.repeat(point, counts + 1)
    keep = piece_hi > piece_lo
    return piece_point[keep], piece_lo[keep], piece_hi[keep]
