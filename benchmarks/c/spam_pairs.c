/* Plain-C reference for the SPAM right-hand side of a 2D periodic ideal gas with pressure only (P = rho e).

   The same algorithm as spam/neighbours.py and spam/passes.py, so that the time ratio measures implementation
   quality only:
     - cell list with cells of at least h, particles counting-sorted by cell (stable), 3 x 3 cells searched,
       each particle gathers its full neighbour list (no Newton's-third-law halving) into a padded table
       nb[i * capacity + k], k < count[i], in the same order as spam.neighbours (cells in offset order,
       particles in index order within a cell);
     - density by summation over that table, self term included [book 3.6];
     - symmetric motion and energy equations with (P/rho^2)_i + (P/rho^2)_j [book 3.9], Lucy's weight [book 1.8],
       periodic nearest image by one conditional shift [book 1.9].
   Every parallel loop is a gather over i (OpenMP static schedule): each thread writes only its own rows.
   Build: cc -O3 -march=native -fopenmp -shared -fPIC (benchmarks/c/spam_pairs.py does it). */

#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Number of OpenMP threads for the passes below. */
void spam_set_threads(int n)
{
    omp_set_num_threads(n);
}

static inline double nearest_image(double d, double length)
{
    if (d > 0.5 * length)
        d -= length;
    else if (d < -0.5 * length)
        d += length;
    return d;
}

/* Lucy's weight w = norm (1 + 3q)(1 - q)^3 and w'/r, q = r/h < 1 [book 1.8]. */
static inline void lucy(double norm, double h, double r, double *w, double *dw_r)
{
    double q = r / h;
    if (q >= 1.0) {
        *w = 0.0;
        *dw_r = 0.0;
        return;
    }
    double u = 1.0 - q;
    *w = norm * ((1.0 + 3.0 * q) * u * u * u);
    *dw_r = norm * (-12.0 * u * u / (h * h));
}

/* Separation (dx, dy) of i and j by nearest image, and Lucy's w and w'/r at their distance. */
static inline void pair(const double *x, int64_t i, int64_t j, double norm, double h, const double *length,
                        double *dx, double *dy, double *w, double *dw_r)
{
    *dx = nearest_image(x[2 * i] - x[2 * j], length[0]);
    *dy = nearest_image(x[2 * i + 1] - x[2 * j + 1], length[1]);
    lucy(norm, h, sqrt(*dx * *dx + *dy * *dy), w, dw_r);
}

/* Map x (n x 2, row-major) into [lower, lower + length) along both axes; result in out. */
void spam_wrap(int64_t n, const double *x, const double *lower, const double *length, double *out)
{
#pragma omp parallel for schedule(static)
    for (int64_t p = 0; p < n; p++) {
        for (int a = 0; a < 2; a++) {
            double s = x[2 * p + a] - lower[a];
            if (s < 0.0 || s >= length[a]) {
                s -= length[a] * floor(s / length[a]);
                if (s >= length[a])
                    s = 0.0;
            }
            out[2 * p + a] = lower[a] + s;
        }
    }
}

/* Neighbour table of n particles in the periodic box [lower, lower + length) with cutoff h.
   Returns 0, or the largest neighbour count if some particle has more than `capacity` (table incomplete). */
int64_t spam_neighbours(int64_t n, const double *x, const double *lower, const double *length, double h,
                        int64_t capacity, int32_t *nb, int32_t *count)
{
    int64_t ncell[2];
    double cell_size[2];
    for (int a = 0; a < 2; a++) {
        ncell[a] = (int64_t)(length[a] / h);
        if (ncell[a] < 1)
            ncell[a] = 1;
        cell_size[a] = length[a] / (double)ncell[a];
    }
    int64_t ncells = ncell[0] * ncell[1];
    int64_t *coords = malloc(sizeof(int64_t) * 2 * n);
    int64_t *cell = malloc(sizeof(int64_t) * n);
    int64_t *start = calloc(ncells + 1, sizeof(int64_t));
    int64_t *fill = malloc(sizeof(int64_t) * ncells);
    int64_t *order = malloc(sizeof(int64_t) * n);

    for (int64_t p = 0; p < n; p++) {
        int64_t c = 0;
        for (int a = 0; a < 2; a++) {
            int64_t k = (int64_t)((x[2 * p + a] - lower[a]) / cell_size[a]);
            if (k >= ncell[a])
                k = ncell[a] - 1;
            else if (k < 0)
                k = 0;
            coords[2 * p + a] = k;
            c = c * ncell[a] + k;
        }
        cell[p] = c;
        start[c + 1]++;
    }
    for (int64_t c = 0; c < ncells; c++)
        start[c + 1] += start[c];
    memcpy(fill, start, sizeof(int64_t) * ncells);
    for (int64_t p = 0; p < n; p++)
        order[fill[cell[p]]++] = p;

    const double h2 = h * h;
    int64_t overflow = 0;
#pragma omp parallel for schedule(static) reduction(max : overflow)
    for (int64_t i = 0; i < n; i++) {
        int64_t found = 0;
        for (int o0 = -1; o0 <= 1; o0++) {
            /* with fewer than 3 cells some offsets alias the same cell: visit each cell once */
            if ((ncell[0] == 1 && o0 != -1) || (ncell[0] == 2 && o0 == 1))
                continue;
            int64_t k0 = ((coords[2 * i] + o0) % ncell[0] + ncell[0]) % ncell[0];
            for (int o1 = -1; o1 <= 1; o1++) {
                if ((ncell[1] == 1 && o1 != -1) || (ncell[1] == 2 && o1 == 1))
                    continue;
                int64_t k1 = ((coords[2 * i + 1] + o1) % ncell[1] + ncell[1]) % ncell[1];
                int64_t c = k0 * ncell[1] + k1;
                for (int64_t s = start[c]; s < start[c + 1]; s++) {
                    int64_t j = order[s];
                    if (j == i)
                        continue;
                    double dx = nearest_image(x[2 * i] - x[2 * j], length[0]);
                    double dy = nearest_image(x[2 * i + 1] - x[2 * j + 1], length[1]);
                    if (dx * dx + dy * dy < h2) {
                        if (found < capacity)
                            nb[i * capacity + found] = (int32_t)j;
                        found++;
                    }
                }
            }
        }
        count[i] = (int32_t)found;
        if (found > capacity && found > overflow)
            overflow = found;
    }
    free(coords);
    free(cell);
    free(start);
    free(fill);
    free(order);
    return overflow;
}

/* rho_i = sum_j m_j w_ij, self term included [book 3.6]. */
void spam_density(int64_t n, const double *x, const double *mass, const int32_t *nb, int64_t capacity,
                  const int32_t *count, double norm, double h, const double *length, double *rho)
{
    const double w0 = norm;
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; i++) {
        double s = mass[i] * w0;
        const int32_t *row = nb + i * capacity;
        for (int32_t k = 0; k < count[i]; k++) {
            int64_t j = row[k];
            double dx, dy, w, dw_r;
            pair(x, i, j, norm, h, length, &dx, &dy, &w, &dw_r);
            s += mass[j] * w;
        }
        rho[i] = s;
    }
}

/* s_i = -P_i / rho_i^2 with the 2D ideal gas P = (gamma - 1) rho e = rho e. */
void spam_pressure(int64_t n, const double *rho, const double *e, double *s)
{
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; i++)
        s[i] = -(rho[i] * e[i]) / (rho[i] * rho[i]);
}

/* dv_i/dt = sum_j m_j (s_i + s_j) grad_i w_ij,  de_i/dt = 1/2 sum_j m_j (s_i + s_j) (v_j - v_i) . grad_i w_ij,
   s = -P/rho^2 [book 3.9]. */
void spam_forces(int64_t n, const double *x, const double *v, const double *mass, const double *s,
                 const int32_t *nb, int64_t capacity, const int32_t *count, double norm, double h,
                 const double *length, double *acc, double *e_dot)
{
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; i++) {
        double ax = 0.0, ay = 0.0, edot = 0.0;
        const int32_t *row = nb + i * capacity;
        for (int32_t k = 0; k < count[i]; k++) {
            int64_t j = row[k];
            double dx, dy, w, dw_r;
            pair(x, i, j, norm, h, length, &dx, &dy, &w, &dw_r);
            double gx = dw_r * dx, gy = dw_r * dy;
            double s_pair = s[i] + s[j];
            ax += mass[j] * (s_pair * gx);
            ay += mass[j] * (s_pair * gy);
            edot += 0.5 * mass[j] * (s_pair * (v[2 * j] - v[2 * i]) * gx + s_pair * (v[2 * j + 1] - v[2 * i + 1]) * gy);
        }
        acc[2 * i] = ax;
        acc[2 * i + 1] = ay;
        e_dot[i] = edot;
    }
}

/* One right-hand side on the packed state y (n x 5: x, y, vx, vy, e) into dy (n x 5), as spam.rates does it:
   wrap, neighbour table, density, pressure, forces. Work arrays (xw n x 2, rho, s: n) are the caller's.
   Returns 0 or the neighbour count that overflowed `capacity`. */
int64_t spam_rhs(int64_t n, const double *y, const double *mass, const double *lower, const double *length,
                 double norm, double h, int64_t capacity, int32_t *nb, int32_t *count, double *xw, double *v,
                 double *e, double *rho, double *s, double *acc, double *e_dot, double *dy)
{
#pragma omp parallel for schedule(static)
    for (int64_t p = 0; p < n; p++) {
        xw[2 * p] = y[5 * p];
        xw[2 * p + 1] = y[5 * p + 1];
        v[2 * p] = y[5 * p + 2];
        v[2 * p + 1] = y[5 * p + 3];
        e[p] = y[5 * p + 4];
    }
    spam_wrap(n, xw, lower, length, xw);
    int64_t overflow = spam_neighbours(n, xw, lower, length, h, capacity, nb, count);
    if (overflow)
        return overflow;
    spam_density(n, xw, mass, nb, capacity, count, norm, h, length, rho);
    spam_pressure(n, rho, e, s);
    spam_forces(n, xw, v, mass, s, nb, capacity, count, norm, h, length, acc, e_dot);
#pragma omp parallel for schedule(static)
    for (int64_t p = 0; p < n; p++) {
        dy[5 * p] = v[2 * p];
        dy[5 * p + 1] = v[2 * p + 1];
        dy[5 * p + 2] = acc[2 * p];
        dy[5 * p + 3] = acc[2 * p + 1];
        dy[5 * p + 4] = e_dot[p];
    }
    return 0;
}
