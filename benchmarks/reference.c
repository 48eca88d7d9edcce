/* Compiled scalar reference for the benchmark: the same closed-form
 * Routh-Hurwitz/discriminant test as slingstab.kernels, one thread, plain C.
 * Built by bench_sweep.py with the machine's C compiler; not part of the package. */
#include <math.h>
#include <stdint.h>

static const double R = 64.0 * 2.220446049250313e-16;

static inline int sgn(double x, double tol) { return x > tol ? 1 : (x < -tol ? -1 : 0); }

static inline uint8_t quadratic(double c1, double c0, double tol1, double tol0) {
    int s1 = sgn(c1, tol1), s0 = sgn(c0, tol0);
    int cplx = c1 * c1 < 4.0 * c0;
    int st = !cplx && (s0 < 0 || s1 < 0);
    int dy = cplx && s1 < 0;
    uint8_t code = (st ? 1 : 0) | (dy ? 2 : 0);
    if (!code && (s0 == 0 || (cplx && s1 == 0))) code = 4;
    return code;
}

static inline uint8_t cubic(double a2, double a1, double a0, double tol2, double tol1, double tol0) {
    int s0 = sgn(a0, tol0);
    double h = a2 * a1 - a0;
    int sh = sgn(h, fabs(a2) * tol1 + fabs(a1) * tol2 + tol0);
    double disc = 18.0 * a2 * a1 * a0 - 4.0 * a2 * a2 * a2 * a0 + a2 * a2 * a1 * a1 - 4.0 * a1 * a1 * a1 - 27.0 * a0 * a0;
    int cplx = disc < 0.0;
    int rp = !cplx && (sgn(a2, tol2) < 0 || sgn(a1, tol1) < 0);
    int st = s0 < 0 || (rp && s0 != 0) || (!cplx && s0 == 0 && rp);
    int dy = cplx && sh < 0;
    uint8_t code = (st ? 1 : 0) | (dy ? 2 : 0);
    if (!code && (s0 == 0 || (cplx && sh == 0))) code = 4;
    return code;
}

static inline uint8_t combine(uint8_t lon, uint8_t lat) {
    uint8_t unstable = (lon | lat) & 3;
    return unstable ? unstable : (lon | lat) & 4;
}

/* lon, lat, both: [nt][nb][nm][nl] */
void classify_grid(const double *m_ax, long nm, const double *l_ax, long nl, const double *t_ax, long nt,
                   const double *b_ax, long nb, uint8_t *lon, uint8_t *lat, uint8_t *both) {
    long idx = 0;
    for (long it = 0; it < nt; ++it)
        for (long ib = 0; ib < nb; ++ib)
            for (long im = 0; im < nm; ++im) {
                double t = t_ax[it], b = b_ax[ib], m = m_ax[im];
                double c = 1.0 / sqrt(1.0 + t * t), s = t * c;
                double s2 = s * s, c2 = c * c, t2 = t * t, opm = 1.0 + m, k = opm / c;
                double a2 = 2.0 * t * (b + m * (s2 + b * c2)) / opm - m * t + t * (1.0 + c2);
                double k1 = (s2 * (4.0 * b * opm - 2.0 * b * t2 * (m - 1.0) - m * (3.0 - t2)) - 3.0 * m * m * t2) / opm;
                double g0 = 2.0 * t / opm, k0 = m * s2 * (1.0 + b * t2) + m * m * t2;
                double tol2 = R * (2.0 * t * (b + m * (s2 + b * c2)) / opm + m * t + t * (1.0 + c2));
                double t1 = (s2 * (4.0 * b * opm + 2.0 * b * t2 * fabs(m - 1.0) + m * (3.0 + t2)) + 3.0 * m * m * t2) / opm;
                double c1 = t * (1.0 - m), tolc1 = R * t * (1.0 + m), mt2 = m * t2;
                for (long il = 0; il < nl; ++il, ++idx) {
                    double w2 = k / l_ax[il];
                    double a1 = w2 + k1, a0 = g0 * ((b + m) * w2 - k0);
                    uint8_t vlon = cubic(a2, a1, a0, tol2, R * (w2 + t1), R * g0 * ((b + m) * w2 + k0));
                    uint8_t vlat = quadratic(c1, w2 - mt2, tolc1, R * (w2 + mt2));
                    lon[idx] = vlon;
                    lat[idx] = vlat;
                    both[idx] = combine(vlon, vlat);
                }
            }
}
