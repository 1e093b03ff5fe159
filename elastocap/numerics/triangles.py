"""Which triangles of a planar mesh contain which query points, vectorised (no loop over the points).

Generic: the triangles may overlap (the image of a folded map), and every (triangle, point) pair with the
point inside the triangle (barycentric coordinates >= -1e-9) is returned. The query points are binned on a
uniform grid of about n/4 cells; each triangle is tested against the points of the cells its bounding box
covers.
"""

from __future__ import annotations

import numpy as np

_INSIDE_TOL = 1e-9


def points_in_triangles(tri_xy, qx, qy, chunk=40000):
    """All (triangle, query) index pairs with query point (qx, qy) inside triangle tri_xy (shape (t, 3, 2))."""
    n = len(qx)
    x0, x1, y0, y1 = qx.min(), qx.max(), qy.min(), qy.max()
    nbx = nby = max(1, int(np.sqrt(n / 4.0)))
    hx = max(x1 - x0, 1e-12) / nbx
    hy = max(y1 - y0, 1e-12) / nby
    bx = np.minimum(((qx - x0) / hx).astype(np.int64), nbx - 1)
    by = np.minimum(((qy - y0) / hy).astype(np.int64), nby - 1)
    cell_of_query = bx * nby + by
    order = np.argsort(cell_of_query, kind="stable")
    counts = np.bincount(cell_of_query, minlength=nbx * nby)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])

    txmin, txmax = tri_xy[:, :, 0].min(1), tri_xy[:, :, 0].max(1)
    tymin, tymax = tri_xy[:, :, 1].min(1), tri_xy[:, :, 1].max(1)
    live = np.nonzero((txmax >= x0) & (txmin <= x1) & (tymax >= y0) & (tymin <= y1))[0]
    out_t, out_q = [], []
    for lo in range(0, len(live), chunk):
        tri = live[lo:lo + chunk]
        ix0 = np.clip(np.floor((txmin[tri] - x0) / hx), 0, nbx - 1).astype(np.int64)
        ix1 = np.clip(np.floor((txmax[tri] - x0) / hx), 0, nbx - 1).astype(np.int64)
        iy0 = np.clip(np.floor((tymin[tri] - y0) / hy), 0, nby - 1).astype(np.int64)
        iy1 = np.clip(np.floor((tymax[tri] - y0) / hy), 0, nby - 1).astype(np.int64)
        ny = iy1 - iy0 + 1
        ncell = (ix1 - ix0 + 1) * ny
        rep = np.repeat(np.arange(len(tri)), ncell)
        local = np.arange(len(rep)) - np.repeat(np.cumsum(ncell) - ncell, ncell)
        cell = (ix0[rep] + local // ny[rep]) * nby + iy0[rep] + local % ny[rep]
        cnt = counts[cell]
        rep2 = np.repeat(rep, cnt)
        local2 = np.arange(len(rep2)) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        query = order[np.repeat(starts[cell], cnt) + local2]
        t = tri[rep2]
        v = tri_xy[t]
        e1, e2 = v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]
        det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
        rx, ry = qx[query] - v[:, 0, 0], qy[query] - v[:, 0, 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            l1 = (rx * e2[:, 1] - ry * e2[:, 0]) / det
            l2 = (e1[:, 0] * ry - e1[:, 1] * rx) / det
        with np.errstate(invalid="ignore"):
            inside = ((det != 0) & (l1 >= -_INSIDE_TOL) & (l2 >= -_INSIDE_TOL)
                      & (l1 + l2 <= 1 + _INSIDE_TOL))
        out_t.append(t[inside])
        out_q.append(query[inside])
    if not out_t:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    return np.concatenate(out_t), np.concatenate(out_q)
