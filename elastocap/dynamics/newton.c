/* The simplified Newton iterations of one BDF step and the factorisation and solves of its bordered banded
   matrix, compiled beside the generated residual: docs/newton.md is what they compute, step by step (the
   iterations N1-N7, the factorisation F1-F4, the solves S1-S2), the same description as the Python of
   elastocap/numerics/bdf.py (newton_iterations) and elastocap/numerics/linalg.py (BorderedBandedLU, without
   refinement); tests/test_newton.py runs both on the same inputs.

   The residual of docs/model.md section 3 is the generated function ELASTOCAP_RESIDUAL (bdf_residual:
   (y, ghist, a0, p) -> (R, g)); the admissibility test is ElastocapillaryProblem.admissible, the row scale
   ElastocapillaryProblem.row_scale.

   This file is appended to the generated source by elastocap/dynamics/codegen.py after the declarations that
   elastocap/dynamics/native.py writes (c_header): the struct elastocap_newton_data, the prototypes of the
   exported functions ELASTOCAP_NEWTON, ELASTOCAP_FACTORISE, ELASTOCAP_SOLVE and ELASTOCAP_GBSV, the names of
   the generated functions called, and the state layout of elastocap/dynamics/layout.py (ELASTOCAP_N_FIELDS,
   ELASTOCAP_FIELD_*, ELASTOCAP_KIND_*). Nothing here repeats them. */

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* These loops are compiled at -O3, the generated residual above them at the flags of codegen.CFLAGS: with
   floating-point contraction off and no reassociation the doubles are the same at every level. */
#pragma GCC optimize ("O3")


/* ElastocapillaryProblem.row_scale (docs/newton.md, N2): per row, sum over the kinds of unknown of
   |A| size(kind) + sum |dR/dgdot| (|a0 g| + |ghist|), at least ELASTOCAP_ROW_SCALE_FLOOR; the sizes of the kinds
   as ElastocapillaryProblem._group_scale. */
static void row_scale(const elastocap_newton_data *d, const double *y, const double *g, double *scale,
                      double *sizes) {
    const long long f = ELASTOCAP_N_FIELDS, ng = ELASTOCAP_N_KINDS;
    for (long long c = 0; c < f; ++c) {  /* the kinds begin with the fields */
        double largest = 0.0;
        for (long long i = 0; i < d->n_nodes; ++i) {
            double a = fabs(y[i * f + c]);
            largest = a > largest || a != a ? a : largest;
        }
        sizes[c] = largest;
    }
    sizes[ELASTOCAP_KIND_ZM] = sizes[ELASTOCAP_KIND_ZC] = fabs(y[d->izm]);
    sizes[ELASTOCAP_KIND_THETA_SQ] = 1.0;
    for (long long r = 0; r < d->n; ++r) {
        double s = 0.0;
        for (long long c = 0; c < ng; ++c) s += d->abs_A_by_group[r * ng + c] * sizes[c];
        scale[r] = s;
    }
    for (long long e = 0; e < d->n_rg; ++e) {
        long long c = d->rg_cols[e];
        scale[d->rg_rows[e]] += d->abs_Rg[e] * (fabs(d->a0 * g[c]) + fabs(d->ghist[c]));
    }
    for (long long r = 0; r < d->n; ++r)
        scale[r] = scale[r] > ELASTOCAP_ROW_SCALE_FLOOR ? scale[r] : ELASTOCAP_ROW_SCALE_FLOOR;
}

static int relative_residual(const elastocap_newton_data *d, const double *R, const double *scale, double *rel) {
    double largest = 0.0;
    for (long long i = 0; i < d->n; ++i) {
        double q = fabs(R[i]) / scale[i];
        if (!(q < INFINITY)) return 0;
        largest = q > largest ? q : largest;
    }
    *rel = largest;
    return 1;
}

static void banded_solve(const elastocap_newton_data *d, double *b) {
    const long long n = d->nb, kl = d->kl, kd = d->kl + d->ku, ldab = d->ldab;
    const double *ab = d->lu;
    for (long long j = 0; j + 1 < n; ++j) {
        long long lm = kl < n - j - 1 ? kl : n - j - 1;
        long long l = d->piv[j];
        if (l != j) {
            double t = b[l];
            b[l] = b[j];
            b[j] = t;
        }
        double bj = b[j];
        for (long long i = 1; i <= lm; ++i) b[j + i] -= ab[kd + i + j * ldab] * bj;
    }
    for (long long j = n - 1; j >= 0; --j) {
        if (b[j] != 0.0) {
            b[j] /= ab[kd + j * ldab];
            double t = b[j];
            long long i0 = j - kd > 0 ? j - kd : 0;
            for (long long i = j - 1; i >= i0; --i) b[i] -= t * ab[kd + i - j + j * ldab];
        }
    }
}

/* LAPACK dgbtf2: the LU with partial pivoting of the n x n band matrix in lu (column-major, ldab = 2 kl + ku + 1,
   element (i, j) at row kl + ku + i - j of column j; the kl top rows hold the fill-in and must be zero on entry);
   piv 0-based. Returns 0, or 1 + the column of a zero pivot. */
static int gbtf2(long long nb, long long kl, long long ku, long long ldab, double *lu, int *piv) {
    const long long kv = kl + ku;
#define AB(i, j) lu[(kv + (i) - (j)) + (j) * ldab]
    long long ju = 0;
    for (long long j = 0; j < nb; ++j) {
        long long km = kl < nb - 1 - j ? kl : nb - 1 - j;
        long long jp = 0;
        double largest = fabs(AB(j, j));
        for (long long r = 1; r <= km; ++r) {
            if (fabs(AB(j + r, j)) > largest) {
                largest = fabs(AB(j + r, j));
                jp = r;
            }
        }
        piv[j] = (int)(j + jp);
        if (AB(j + jp, j) == 0.0) return (int)(j + 1);
        long long reach = j + ku + jp < nb - 1 ? j + ku + jp : nb - 1;
        ju = ju > reach ? ju : reach;
        if (jp != 0) {
            for (long long c = j; c <= ju; ++c) {
                double t = AB(j + jp, c);
                AB(j + jp, c) = AB(j, c);
                AB(j, c) = t;
            }
        }
        if (km > 0) {
            double inverse = 1.0 / AB(j, j);
            for (long long i = 1; i <= km; ++i) AB(j + i, j) *= inverse;
            for (long long c = j + 1; c <= ju; ++c) {
                double a = AB(j, c);
                if (a != 0.0)
                    for (long long i = 1; i <= km; ++i) AB(j + i, c) -= AB(j + i, j) * a;
            }
        }
    }
#undef AB
    return 0;
}

/* The solution of the n x n band system A x = b (A in lu as gbtf2 takes it, overwritten by its factors; b
   overwritten by x): LAPACK dgbsv. Returns gbtf2's code. */
int ELASTOCAP_GBSV(long long n, long long kl, long long ku, long long ldab, double *lu, int *piv, double *b) {
    int info = gbtf2(n, kl, ku, ldab, lu, piv);
    if (info != 0) return info;
    elastocap_newton_data d;
    d.nb = n; d.kl = kl; d.ku = ku; d.ldab = ldab; d.lu = lu; d.piv = piv;
    banded_solve(&d, b);
    return 0;
}

/* The LU of the Newton matrix given by its values on the pattern (linalg.BorderedBandedLU): the banded block
   and the border assembled as BorderedBandedLayout.blocks does (entries summed in order), the banded block
   factored by LAPACK dgbtf2's algorithm (partial pivoting, unit lower band of width kl, upper of kl + ku),
   X = A11^-1 A12 column by column, and the k x k Schur complement A22 - A21 X inverted by Gauss-Jordan with
   partial pivoting. The outputs lu (column-major, zeroed by the caller), piv, X, A21 and schur_inverse are
   those of elastocap_newton_data. Returns 0, or 1 + the column of a zero pivot, or -1 for a singular or
   non-finite Schur complement. */
int ELASTOCAP_FACTORISE(long long nb, long long k, long long kl, long long ku, long long ldab,
                        long long n_inner, const long long *inner, const long long *inner_index,
                        long long n_right, const long long *right, const long long *right_index,
                        long long n_bottom, const long long *bottom, const long long *bottom_index,
                        const double *values, double *lu, int *piv, double *X, double *A21,
                        double *schur_inverse, double *work) {
    const long long n = nb + k;
    double *A12 = work, *bottom_rows = A12 + nb * k, *schur = bottom_rows + k * n, *x = schur + k * k;
    memset(A12, 0, sizeof(double) * (size_t)(nb * k + k * n));
    for (long long e = 0; e < n_inner; ++e) lu[inner_index[e]] += values[inner[e]];
    for (long long e = 0; e < n_right; ++e) A12[right_index[e]] += values[right[e]];
    for (long long e = 0; e < n_bottom; ++e) bottom_rows[bottom_index[e]] += values[bottom[e]];
    int info = gbtf2(nb, kl, ku, ldab, lu, piv);
    if (info != 0) return info;
    elastocap_newton_data d;
    d.nb = nb; d.kl = kl; d.ku = ku; d.ldab = ldab; d.lu = lu; d.piv = piv;
    for (long long c = 0; c < k; ++c) {
        for (long long r = 0; r < nb; ++r) x[r] = A12[r * k + c];
        banded_solve(&d, x);
        for (long long r = 0; r < nb; ++r) X[r * k + c] = x[r];
    }
    for (long long r = 0; r < k; ++r)
        for (long long c = 0; c < nb; ++c) A21[r * nb + c] = bottom_rows[r * n + c];
    for (long long r = 0; r < k; ++r) {
        for (long long c = 0; c < k; ++c) {
            double s = 0.0;
            for (long long t = 0; t < nb; ++t) s += A21[r * nb + t] * X[t * k + c];
            schur[r * k + c] = bottom_rows[r * n + nb + c] - s;
            schur_inverse[r * k + c] = r == c ? 1.0 : 0.0;
        }
    }
    for (long long c = 0; c < k; ++c) {
        long long p = c;
        for (long long r = c + 1; r < k; ++r)
            if (fabs(schur[r * k + c]) > fabs(schur[p * k + c])) p = r;
        if (!(schur[p * k + c] != 0.0)) return -1;
        for (long long t = 0; t < k; ++t) {
            double a = schur[c * k + t], b = schur_inverse[c * k + t];
            schur[c * k + t] = schur[p * k + t]; schur_inverse[c * k + t] = schur_inverse[p * k + t];
            schur[p * k + t] = a; schur_inverse[p * k + t] = b;
        }
        double inverse = 1.0 / schur[c * k + c];
        for (long long t = 0; t < k; ++t) { schur[c * k + t] *= inverse; schur_inverse[c * k + t] *= inverse; }
        for (long long r = 0; r < k; ++r) {
            if (r == c) continue;
            double f = schur[r * k + c];
            for (long long t = 0; t < k; ++t) {
                schur[r * k + t] -= f * schur[c * k + t];
                schur_inverse[r * k + t] -= f * schur_inverse[c * k + t];
            }
        }
    }
    for (long long e = 0; e < k * k; ++e)
        if (!isfinite(schur_inverse[e])) return -1;
    return 0;
}

static void solve(const elastocap_newton_data *d, const double *rhs, double *x, double *work) {
    const long long nb = d->nb, k = d->k;
    memcpy(x, rhs, (size_t)nb * sizeof(double));
    banded_solve(d, x);
    for (long long r = 0; r < k; ++r) {
        double s = 0.0;
        for (long long c = 0; c < nb; ++c) s += d->A21[r * nb + c] * x[c];
        work[r] = rhs[nb + r] - s;
    }
    for (long long r = 0; r < k; ++r) {
        double s = 0.0;
        for (long long c = 0; c < k; ++c) s += d->schur_inverse[r * k + c] * work[c];
        x[nb + r] = s;
    }
    for (long long r = 0; r < nb; ++r) {
        double s = 0.0;
        for (long long c = 0; c < k; ++c) s += d->X[r * k + c] * x[nb + c];
        x[r] -= s;
    }
}

/* The solution of A x = rhs with the factors of ELASTOCAP_FACTORISE in d (nb, k, kl, ku, ldab, lu, piv, X, A21,
   schur_inverse; work: k doubles): the solve of the iterations. */
void ELASTOCAP_SOLVE(const elastocap_newton_data *d, const double *rhs, double *x, double *work) {
    solve(d, rhs, x, work);
}

static int admissible(const elastocap_newton_data *d, const double *y) {
    double zm = y[d->izm], zc = d->izc >= 0 ? y[d->izc] : 0.0;
    if (!(zc < zm && zm < 1.0) || zc < -d->zc_slack) return 0;
    const long long f = ELASTOCAP_N_FIELDS, nn = d->n_nodes;
    const double *H = y + ELASTOCAP_FIELD_H;  /* the gap of node i at H[i * f] */
    double least = INFINITY;
    if (d->with_film) {
        for (long long i = 0; i < nn; ++i) least = H[i * f] < least ? H[i * f] : least;
    } else {
        for (long long i = 0; i + 1 < nn; ++i) {
            double s = H[i * f] + H[(i + 1) * f];
            least = s < least ? s : least;
        }
    }
    return least > 0.0;
}

/* VariableOrderBDF._iterate from y: returns 1 converged (y, R, g of the converged iterate), 0 not (those of the best iterate,
   or y unchanged if none had a finite residual), -1 if out of memory. out: [relative residual, iterations,
   solves, relative residual of the first iterate]. */
int ELASTOCAP_NEWTON(const elastocap_newton_data *d, double *y, double *R, double *g, double *out) {
    const long long n = d->n, m = d->m;
    long long sz_arg, sz_res, sz_iw, sz_w;
    ELASTOCAP_RESIDUAL_WORK(&sz_arg, &sz_res, &sz_iw, &sz_w);
    double *buffer = malloc(sizeof(double) * (size_t)(5 * n + 2 * m + d->k + ELASTOCAP_N_KINDS + sz_w + 1));
    long long *iw = malloc(sizeof(long long) * (size_t)(sz_iw + 1));
    const double **arg = malloc(sizeof(double *) * (size_t)(sz_arg > 4 ? sz_arg : 4));
    double **res = malloc(sizeof(double *) * (size_t)(sz_res > 2 ? sz_res : 2));
    if (!buffer || !iw || !arg || !res) {
        free(buffer); free(iw); free(arg); free(res);
        return -1;
    }
    double *best_y = buffer, *best_R = best_y + n, *dy = best_R + n, *scale = dy + n, *start = scale + n;
    double *best_g = start + n, *sizes = best_g + m, *work = sizes + ELASTOCAP_N_KINDS, *w = work + d->k;
    double a0 = d->a0;
    double best_rel = INFINITY, previous = INFINITY, rel = INFINITY, first = INFINITY;
    memcpy(start, y, (size_t)n * sizeof(double));
    int converged = 0, have_best = 0;
    long long it = 0, solves = 0;
    arg[0] = y; arg[1] = d->ghist; arg[2] = &a0; arg[3] = d->p;
    res[0] = R; res[1] = g;
    for (it = 0;; ++it) {
        ELASTOCAP_RESIDUAL(arg, res, iw, w, 0);
        if (it == 0) row_scale(d, y, g, scale, sizes);
        if (!relative_residual(d, R, scale, &rel)) break;
        if (rel < d->tol) {
            converged = 1;
            break;
        }
        if (it == 0) first = rel;
        if (rel < best_rel) {
            best_rel = rel;
            have_best = 1;
            memcpy(best_y, y, (size_t)n * sizeof(double));
            memcpy(best_R, R, (size_t)n * sizeof(double));
            memcpy(best_g, g, (size_t)m * sizeof(double));
        }
        if (it == d->max_newton || (it >= 1 && rel > d->slow_factor * previous)) break;
        previous = rel;
        solve(d, R, dy, work);
        ++solves;
        double total = 0.0;
        for (long long i = 0; i < n; ++i) {
            dy[i] = d->damping * dy[i];
            total += dy[i];
            y[i] -= dy[i];
        }
        if (!isfinite(total) || !admissible(d, y)) break;
    }
    if (!converged) {
        if (have_best) {
            memcpy(y, best_y, (size_t)n * sizeof(double));
            memcpy(R, best_R, (size_t)n * sizeof(double));
            memcpy(g, best_g, (size_t)m * sizeof(double));
        } else {
            memcpy(y, start, (size_t)n * sizeof(double));
        }
        rel = best_rel;
    }
    out[0] = rel;
    out[1] = (double)it;
    out[2] = (double)solves;
    out[3] = first;
    free(buffer); free(iw); free(arg); free(res);
    return converged;
}
