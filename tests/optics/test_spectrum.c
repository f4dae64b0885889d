/* Colour: the embedded CIE tables against the CSV files, interpolation, D65 white through the
 * whole pipeline, and the sRGB matrix against its definition from the primaries.
 * Usage: test_optics_spectrum DATA_DIR (the folder holding the CSV tables). */
#include "optics/optics.h"
#include "tests/check.h"

#include <stdlib.h>
#include <string.h>

#define ROWS 81

/* Reads "lambda,v1[,v2,v3]" rows, skipping comments and the header; returns the row count. */
static int read_csv(const char *dir, const char *name, int columns, double out[ROWS][4])
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "cannot open %s\n", path);
        return 0;
    }
    char line[256];
    int rows = 0;
    while (fgets(line, sizeof line, f) && rows < ROWS) {
        if (line[0] < '0' || line[0] > '9')
            continue;
        char *p = line;
        for (int c = 0; c <= columns; c++) {
            out[rows][c] = strtod(p, &p);
            if (*p == ',')
                p++;
        }
        rows++;
    }
    fclose(f);
    return rows;
}

static void test_tables(const char *dir)
{
    double cmf[ROWS][4], d65[ROWS][4];
    CHECK(read_csv(dir, "cie1931_2deg_5nm.csv", 3, cmf) == ROWS);
    CHECK(read_csv(dir, "d65_5nm.csv", 1, d65) == ROWS);
    double sum[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < ROWS; i++) {
        double l = 380.0 + 5.0 * i, xyz[3];
        CHECK_NEAR(cmf[i][0], l, 0.0);
        optics_cmf(l, xyz);
        for (int c = 0; c < 3; c++) {
            CHECK_NEAR(xyz[c], cmf[i][c + 1], 0.0);
            sum[c] += d65[i][1] * cmf[i][c + 1];
        }
        CHECK_NEAR(optics_spectrum_power(OPTICS_SPECTRUM_D65, l), d65[i][1], 0.0);
        CHECK_NEAR(optics_spectrum_power(OPTICS_SPECTRUM_EQUAL, l), 1.0, 0.0);
        if (i + 1 < ROWS) { /* linear in between */
            double mid[3];
            optics_cmf(l + 2.5, mid);
            CHECK_NEAR(mid[1], 0.5 * (cmf[i][2] + cmf[i + 1][2]), 1e-15);
            CHECK_NEAR(optics_spectrum_power(OPTICS_SPECTRUM_D65, l + 1.0),
                       0.8 * d65[i][1] + 0.2 * d65[i + 1][1], 1e-12);
        }
    }
    /* optics-data.md: D65 summed on the 5 nm grid is XYZ = (0.95043, 1, 1.08880) */
    CHECK_NEAR(sum[0] / sum[1], 0.95043, 5e-6);
    CHECK_NEAR(sum[2] / sum[1], 1.08880, 5e-6);
    double xyz[3] = {sum[0] / sum[1], 1.0, sum[2] / sum[1]}, rgb[3];
    optics_xyz_to_linear_srgb(xyz, rgb);
    for (int c = 0; c < 3; c++)
        CHECK_NEAR(rgb[c], 1.0, 1.2e-4);
}

static void test_outside_range(void)
{
    const double ls[5] = {379.999, 780.001, -1.0, 1e9, NAN};
    for (int i = 0; i < 5; i++) {
        double xyz[3] = {1.0, 1.0, 1.0};
        optics_cmf(ls[i], xyz);
        CHECK(xyz[0] == 0.0 && xyz[1] == 0.0 && xyz[2] == 0.0);
        CHECK(optics_spectrum_power(OPTICS_SPECTRUM_D65, ls[i]) == 0.0);
        CHECK(optics_spectrum_power(OPTICS_SPECTRUM_EQUAL, ls[i]) == 0.0);
    }
}

/* The CMFs against the Wyman–Sloan–Shirley 2013 multi-lobe fit (JCGT 2(2)): an independent
 * description of the same curves, good to about 0.025 everywhere. */
static double lobe(double l, double mu, double s1, double s2)
{
    double t = (l - mu) * (l < mu ? s1 : s2);
    return exp(-0.5 * t * t);
}

static void test_cmf_shape(void)
{
    for (double l = 380.0; l <= 780.0; l += 1.0) {
        double xyz[3];
        optics_cmf(l, xyz);
        double x = 0.362 * lobe(l, 442.0, 0.0624, 0.0374) + 1.056 * lobe(l, 599.8, 0.0264, 0.0323) -
                   0.065 * lobe(l, 501.1, 0.0490, 0.0382);
        double y = 0.821 * lobe(l, 568.8, 0.0213, 0.0247) + 0.286 * lobe(l, 530.9, 0.0613, 0.0322);
        double z = 1.217 * lobe(l, 437.0, 0.0845, 0.0278) + 0.681 * lobe(l, 459.0, 0.0385, 0.0725);
        CHECK_NEAR(xyz[0], x, 0.025);
        CHECK_NEAR(xyz[1], y, 0.025);
        CHECK_NEAR(xyz[2], z, 0.035);
    }
}

/* The sRGB → XYZ matrix from the primaries and the D65 white, columns scaled so that
 * RGB (1, 1, 1) is the white; its inverse must be optics_xyz_to_linear_srgb. */
static void test_srgb_matrix(void)
{
    const double x[3] = {0.64, 0.30, 0.15}, y[3] = {0.33, 0.60, 0.06};
    const double white[3] = {0.95047, 1.0, 1.08883};
    double p[3][3];
    for (int j = 0; j < 3; j++) {
        p[0][j] = x[j] / y[j];
        p[1][j] = 1.0;
        p[2][j] = (1.0 - x[j] - y[j]) / y[j];
    }
    /* scale factors by Cramer's rule: p · scale = white */
    double det = p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) -
                 p[0][1] * (p[1][0] * p[2][2] - p[1][2] * p[2][0]) +
                 p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0]);
    double scale[3];
    for (int j = 0; j < 3; j++) {
        double q[3][3];
        memcpy(q, p, sizeof q);
        for (int i = 0; i < 3; i++)
            q[i][j] = white[i];
        scale[j] = (q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) -
                    q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
                    q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0])) / det;
    }
    const double rgbs[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.2, 0.5, 0.9}};
    for (int k = 0; k < 4; k++) {
        double xyz[3] = {0, 0, 0}, back[3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                xyz[i] += p[i][j] * scale[j] * rgbs[k][j];
        optics_xyz_to_linear_srgb(xyz, back);
        for (int c = 0; c < 3; c++)
            CHECK_NEAR(back[c], rgbs[k][c], 1e-12);
    }
    /* and it is the IEC 61966-2-1 matrix, whose printed form has 4 decimals */
    const double iec[3][3] = {{3.2406, -1.5372, -0.4986}, {-0.9689, 1.8758, 0.0415},
                              {0.0557, -0.2040, 1.0570}};
    for (int j = 0; j < 3; j++) {
        double e[3] = {j == 0, j == 1, j == 2}, col[3];
        optics_xyz_to_linear_srgb(e, col);
        for (int i = 0; i < 3; i++)
            CHECK_NEAR(col[i], iec[i][j], 4e-4);
    }
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s DATA_DIR\n", argv[0]);
        return 1;
    }
    test_tables(argv[1]);
    test_outside_range();
    test_cmf_shape();
    test_srgb_matrix();
    return check_finish();
}
