/*
 * example_hydro_loop.c - how a C hydro code uses the coolkit table reader.
 *
 * A few gas cells at fixed density (isochoric: the "hydro" here does
 * nothing but keep rho fixed) start at T0 and cool; every step the code
 * calls coolkit_table_advance once for all cells, which integrates the
 * tabulated net cooling exactly over dt (Townsend 2009, ApJS 181, 391), so
 * dt can be set by the hydro (CFL) alone: no cooling sub-cycles, no time
 * step limiter, and a cell never overshoots the table floor or a
 * heating/cooling equilibrium. Prints T(t) of every cell.
 *
 * Build and run (Debian/Ubuntu: apt-get install libhdf5-dev):
 *   D=$(coolkit --include-dir)
 *   cc -std=c99 -O2 -I"$D" $(pkg-config --cflags hdf5) "$D"/example_hydro_loop.c "$D"/coolkit_table.c \
 *      $(pkg-config --libs hdf5) -lm -o example_hydro_loop
 *   ./example_hydro_loop tables/kwh96-uvb.h5 3.0
 * Arguments: table file, redshift (default 0), number of steps (default 12).
 */
#include <stdio.h>
#include <stdlib.h>

#include "coolkit_table.h"

#define N_CELLS 4
/** Initial temperature of every cell [K]. */
#define T_INITIAL 1e6
/** Seconds per megayear (Julian year of 365.25 d, as coolkit.constants.yr). */
#define SECONDS_PER_MYR (1e6 * 365.25 * 86400.0)
/** The step is this fraction of the longest initial cooling time. */
#define DT_OVER_TCOOL_MAX 0.1
#define DEFAULT_STEPS 12

int main(int argc, char **argv)
{
    /* hydrogen number densities of the cells [cm^-3] */
    static const double nH[N_CELLS] = {1e-3, 1e-2, 1e-1, 1.0};
    double rho[N_CELLS], u[N_CELLS], T[N_CELLS], R[N_CELLS], mu[N_CELLS], dt[N_CELLS], T0[N_CELLS];
    const char *path;
    double z = 0.0, gamma, X, t = 0.0, t_cool_max = 0.0;
    int steps = DEFAULT_STEPS, step, k;
    coolkit_options opts = coolkit_default_options(); /* gamma 5/3, raise out of range, verify checksum */
    coolkit_table *table = NULL;
    coolkit_error err;

    if (argc < 2) {
        fprintf(stderr, "usage: %s TABLE.h5 [redshift] [steps]\n", argv[0]);
        return 2;
    }
    path = argv[1];
    if (argc > 2)
        z = strtod(argv[2], NULL);
    if (argc > 3)
        steps = atoi(argv[3]);

    /* 1. once, at start-up: open (and verify) the table */
    if (coolkit_table_open(path, &opts, &table, &err) != COOLKIT_OK) {
        fprintf(stderr, "error %d: %s\n", (int)err.code, err.message);
        return 1;
    }
    gamma = opts.gamma;
    X = coolkit_table_X(table);

    /* 2. initial conditions: rho = n_H m_H / X, and u from T0 with the table's
     *    equilibrium mu(T0, n_H, z): u = k_B T / ((gamma - 1) mu m_H) */
    for (k = 0; k < N_CELLS; k++) {
        rho[k] = nH[k] * COOLKIT_M_H / X;
        T0[k] = T_INITIAL;
    }
    if (coolkit_table_interpolate(table, COOLKIT_MU, N_CELLS, T0, nH, z, mu, &err) != COOLKIT_OK)
        goto fail;
    for (k = 0; k < N_CELLS; k++)
        u[k] = COOLKIT_K_B * T_INITIAL / ((gamma - 1.0) * mu[k] * COOLKIT_M_H);

    /* the time step: here a fixed fraction of the longest cooling time u/R
     * (a real code takes its CFL step; exact integration accepts any dt) */
    if (coolkit_table_rate_and_temperature(table, z, N_CELLS, rho, u, R, T, &err) != COOLKIT_OK)
        goto fail;
    for (k = 0; k < N_CELLS; k++)
        if (u[k] / R[k] > t_cool_max)
            t_cool_max = u[k] / R[k];
    for (k = 0; k < N_CELLS; k++)
        dt[k] = DT_OVER_TCOOL_MAX * t_cool_max;

    printf("# table %s (kind %s, X = %.4f), z = %g, gamma = %.6g\n", path, coolkit_table_kind(table), X, z, gamma);
    printf("# isochoric cooling from T0 = %g K, dt = %.6g Myr\n", T_INITIAL, dt[0] / SECONDS_PER_MYR);
    printf("# %12s", "t [Myr]");
    for (k = 0; k < N_CELLS; k++)
        printf("  T(nH=%-7.0e) [K]", nH[k]);
    printf("\n");

    /* 3. the loop: one call per step for all cells */
    for (step = 0; step <= steps; step++) {
        if (coolkit_table_rate_and_temperature(table, z, N_CELLS, rho, u, NULL, T, &err) != COOLKIT_OK)
            goto fail;
        printf("%14.6e", t / SECONDS_PER_MYR);
        for (k = 0; k < N_CELLS; k++)
            printf("  %18.10e", T[k]);
        printf("\n");
        if (step == steps)
            break;
        /* ... hydro update of rho and u would go here ... */
        if (coolkit_table_advance(table, z, N_CELLS, rho, u, dt, u, &err) != COOLKIT_OK) /* in place */
            goto fail;
        t += dt[0];
    }
    coolkit_table_close(table);
    return 0;

fail:
    fprintf(stderr, "error %d (%s): %s\n", (int)err.code, coolkit_status_message(err.code), err.message);
    coolkit_table_close(table);
    return 1;
}
