/* Tuned C yardstick for the SPAM right-hand side of a 2D periodic ideal gas with pressure only (P = rho e): what a
   careful hand-written loop reaches, beside the line-by-line transliteration of our algorithm in spam_pairs.c.

   Per evaluation: wrap, counting sort into cells of at least h, cell-ordered copies of positions, velocities,
   energies and masses; for each cell its nine neighbour cells with the periodic shift of each precomputed, so a
   pair's separation is x_i - (x_j + shift) with no nearest-image test; then two direct walks over the cells (density,
   then forces and energy), with no neighbour table. The self pair is walked too: it adds the self term to the
   density and nothing to the forces (zero separation). Each walk is a gather over the particles of a cell (OpenMP
   static schedule over cells); the rates are written back to the caller's particle order at the end.
   Needs at least 3 cells along each axis. Build: cc -O3 -march=native -fopenmp -shared -fPIC. */

#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

void walk_set_threads(int n)
{
    omp_set_num_threads(n);
}

/* Lucy's weight w and w'/r at r^2 < h^2 [book 1.8]. */
static inline void lucy(double norm, double h, double r2, double *w, double *dw_r)
{
    double q = sqrt(r2) / h;
    double u = 1.0 - q;
    *w = norm * ((1.0 + 3.0 * q) * u * u * u);
    *dw_r = norm * (-12.0 * u * u / (h * h));
}

/* dy = f(y) for the packed state y (n x 5 per row: x, y, vx, vy, e), rows in y's order.
   Returns 0, or -1 when an axis has fewer than 3 cells. */
int64_t walk_rhs(int64_t n, const double *y, const double *mass, const double *lower, const double *length,
                 double norm, double h, double *dy)
{
    int64_t nc[2];
    double size[2];
    for (int a = 0; a < 2; a++) {
        nc[a] = (int64_t)(length[a] / h);
        if (nc[a] < 3)
            return -1;
        size[a] = length[a] / (double)nc[a];
    }
    const int64_t ncells = nc[0] * nc[1];
    int64_t *cell = malloc(sizeof(int64_t) * n);
    int64_t *start = calloc(ncells + 1, sizeof(int64_t));
    int64_t *fill = malloc(sizeof(int64_t) * ncells);
    int64_t *order = malloc(sizeof(int64_t) * n);
    int64_t *adj = malloc(sizeof(int64_t) * ncells * 9);
    double *shift = malloc(sizeof(double) * ncells * 18);
    double *xs = malloc(sizeof(double) * 2 * n), *vs = malloc(sizeof(double) * 2 * n);
    double *es = malloc(sizeof(double) * n), *ms = malloc(sizeof(double) * n);
    double *rho = malloc(sizeof(double) * n), *s = malloc(sizeof(double) * n);

#pragma omp parallel for schedule(static)
    for (int64_t p = 0; p < n; p++) {
        int64_t c = 0;
        for (int a = 0; a < 2; a++) {
            double u = y[5 * p + a] - lower[a];
            if (u < 0.0 || u >= length[a]) {
                u -= length[a] * floor(u / length[a]);
                if (u >= length[a])
                    u = 0.0;
            }
            int64_t k = (int64_t)(u / size[a]);
            if (k >= nc[a])
                k = nc[a] - 1;
            c = c * nc[a] + k;
        }
        cell[p] = c;
    }
    for (int64_t p = 0; p < n; p++)
        start[cell[p] + 1]++;
    for (int64_t c = 0; c < ncells; c++)
        start[c + 1] += start[c];
    memcpy(fill, start, sizeof(int64_t) * ncells);
    for (int64_t p = 0; p < n; p++)
        order[fill[cell[p]]++] = p;

#pragma omp parallel for schedule(static)
    for (int64_t t = 0; t < n; t++) {  /* cell-ordered copies, positions wrapped into the box */
        int64_t p = order[t];
        for (int a = 0; a < 2; a++) {
            double u = y[5 * p + a] - lower[a];
            if (u < 0.0 || u >= length[a]) {
                u -= length[a] * floor(u / length[a]);
                if (u >= length[a])
                    u = 0.0;
            }
            xs[2 * t + a] = lower[a] + u;
            vs[2 * t + a] = y[5 * p + 2 + a];
        }
        es[t] = y[5 * p + 4];
        ms[t] = mass[p];
    }

#pragma omp parallel for schedule(static)
    for (int64_t c = 0; c < ncells; c++) {  /* neighbour cells and their periodic shifts */
        int64_t c0 = c / nc[1], c1 = c % nc[1];
        int o = 0;
        for (int o0 = -1; o0 <= 1; o0++) {
            int64_t k0 = c0 + o0;
            double s0 = 0.0;
            if (k0 < 0) { k0 += nc[0]; s0 = -length[0]; }
            else if (k0 >= nc[0]) { k0 -= nc[0]; s0 = length[0]; }
            for (int o1 = -1; o1 <= 1; o1++, o++) {
                int64_t k1 = c1 + o1;
                double s1 = 0.0;
                if (k1 < 0) { k1 += nc[1]; s1 = -length[1]; }
                else if (k1 >= nc[1]) { k1 -= nc[1]; s1 = length[1]; }
                adj[9 * c + o] = k0 * nc[1] + k1;
                shift[18 * c + 2 * o] = s0;
                shift[18 * c + 2 * o + 1] = s1;
            }
        }
    }

    const double h2 = h * h;
#pragma omp parallel for schedule(static)
    for (int64_t c = 0; c < ncells; c++) {  /* density, self term included [book 3.6] */
        for (int64_t i = start[c]; i < start[c + 1]; i++) {
            double xi = xs[2 * i], yi = xs[2 * i + 1], sum = 0.0;
            for (int o = 0; o < 9; o++) {
                int64_t cc = adj[9 * c + o];
                double sx = shift[18 * c + 2 * o], sy = shift[18 * c + 2 * o + 1];
                for (int64_t j = start[cc]; j < start[cc + 1]; j++) {
                    double dx = xi - (xs[2 * j] + sx), dy_ = yi - (xs[2 * j + 1] + sy);
                    double r2 = dx * dx + dy_ * dy_;
                    if (r2 < h2) {
                        double w, dw_r;
                        lucy(norm, h, r2, &w, &dw_r);
                        sum += ms[j] * w;
                    }
                }
            }
            rho[i] = sum;
            s[i] = -(rho[i] * es[i]) / (rho[i] * rho[i]);
        }
    }

#pragma omp parallel for schedule(static)
    for (int64_t c = 0; c < ncells; c++) {  /* motion and energy [book 3.9], written in the caller's order */
        for (int64_t i = start[c]; i < start[c + 1]; i++) {
            double xi = xs[2 * i], yi = xs[2 * i + 1], vxi = vs[2 * i], vyi = vs[2 * i + 1], si = s[i];
            double ax = 0.0, ay = 0.0, edot = 0.0;
            for (int o = 0; o < 9; o++) {
                int64_t cc = adj[9 * c + o];
                double sx = shift[18 * c + 2 * o], sy = shift[18 * c + 2 * o + 1];
                for (int64_t j = start[cc]; j < start[cc + 1]; j++) {
                    double dx = xi - (xs[2 * j] + sx), dy_ = yi - (xs[2 * j + 1] + sy);
                    double r2 = dx * dx + dy_ * dy_;
                    if (r2 < h2) {
                        double w, dw_r;
                        lucy(norm, h, r2, &w, &dw_r);
                        double gx = dw_r * dx, gy = dw_r * dy_, sp = ms[j] * (si + s[j]);
                        ax += sp * gx;
                        ay += sp * gy;
                        edot += 0.5 * sp * ((vs[2 * j] - vxi) * gx + (vs[2 * j + 1] - vyi) * gy);
                    }
                }
            }
            int64_t p = order[i];
            dy[5 * p] = vxi;
            dy[5 * p + 1] = vyi;
            dy[5 * p + 2] = ax;
            dy[5 * p + 3] = ay;
            dy[5 * p + 4] = edot;
        }
    }
    free(cell); free(start); free(fill); free(order); free(adj); free(shift);
    free(xs); free(vs); free(es); free(ms); free(rho); free(s);
    return 0;
}
