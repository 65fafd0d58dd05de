/* Blob seeds of fuzz_blob (flag byte + blob): the synthetic table set of
 * tests/support/tfm_synth_tables.h (full, and without a curve table), a
 * tiny two-table blob from lut_gen/lg_blob_writer.h (as is, and with the
 * "fix CRC + size" flags), and a small complete set on 2-point axes with
 * the optional tables of core/tfm_tables.h (a Magic Formula set's).  Build
 * against build/host/lib, run from the root:
 *   gcc -std=c11 -D_POSIX_C_SOURCE=200809L -Icore -Ican -Ilut_gen -Itests/support \
 *       tests/fuzz/seeds/gen_blob.c build/host/lib/libtfm_{lut_gen,tests_support,core}.a -lm
 *   ./a.out OUTDIR */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "tfm_synth_tables.h"
#include "lg_blob_writer.h"
#include "tfm_blob.h"
#include "tfm_tables.h"
static const char *g_out = "/tmp/seeds/fuzz_blob";
static void put(const char *name, const uint8_t *b, size_t n, unsigned flags) {
    char p[256]; snprintf(p, sizeof p, "%s/%s", g_out, name);
    FILE *f = fopen(p, "wb"); fputc((int)flags, f); fwrite(b, 1, n, f); fclose(f);
    printf("%s %zu\n", name, n);
}
int main(int argc, char **argv) {
    if (argc > 1) g_out = argv[1];
    tfm_synth_t s;
    if (tfm_synth_build(NULL, &s) != 0) return 1;
    put("synth", s.blob, s.len, 0);
    tfm_synth_opts_t o = {0}; o.omit_id = TFM_TABLE_MUX_BRAKE_CURVE; o.tire_id = "synth-b";
    tfm_synth_t s2; tfm_synth_build(&o, &s2); put("synth_nocurve", s2.blob, s2.len, 1);
    lg_blob_builder_t *b = lg_blob_new("tiny", "seed 1");
    double ax[3] = {0, 1000, 3000}; double mu[2] = {0.1, 1.2};
    int a0 = lg_blob_add_axis(b, TFM_QTY_VERTICAL_LOAD, TFM_UNIT_NEWTON, 4, ax, 3);
    int a1 = lg_blob_add_axis(b, TFM_QTY_ROAD_FRICTION, TFM_UNIT_NONE, 16, mu, 2);
    int axes[3] = {a0, a1, 0}; double v[6] = {1, 1.1, 0.9, 1, 0.8, 0.7};
    lg_blob_add_table(b, TFM_TABLE_MU_PEAK_BRAKE, TFM_UNIT_NONE, 12, 2, axes, v);
    int axes1[3] = {a0, 0, 0};
    lg_blob_add_table(b, TFM_TABLE_TRAIL, TFM_UNIT_METRE, 14, 1, axes1, v);
    uint8_t *out; size_t n; if (lg_blob_finish(b, &out, &n) != 0) return 2;
    put("tiny", out, n, 0);
    put("tiny_fixcrc", out, n, 3);
    /* every scalar table 1..16 and the optional ones on 2-point axes */
    lg_blob_builder_t *m = lg_blob_new("optional", "seed 2");
    double ld[2] = {1000, 8000}, mv[2] = {0.1, 1.2}, pr[2] = {150, 300}, sl[2] = {0, 1};
    int l0 = lg_blob_add_axis(m, TFM_QTY_VERTICAL_LOAD, TFM_UNIT_NEWTON, 0, ld, 2);
    int l1 = lg_blob_add_axis(m, TFM_QTY_ROAD_FRICTION, TFM_UNIT_NONE, 12, mv, 2);
    int l2 = lg_blob_add_axis(m, TFM_QTY_PRESSURE, TFM_UNIT_KPA, 4, pr, 2);
    int l3 = lg_blob_add_axis(m, TFM_QTY_SLIP_RATIO, TFM_UNIT_NONE, 12, sl, 2);
    static const struct { int id, unit; double v; } k[] = {
        {1, TFM_UNIT_NONE, 1.0}, {2, TFM_UNIT_NONE, 1.0}, {3, TFM_UNIT_NONE, 0.9}, {4, TFM_UNIT_NONE, 0.12},
        {5, TFM_UNIT_NONE, 0.1}, {6, TFM_UNIT_RAD, 0.12}, {7, TFM_UNIT_NONE, 20.0}, {8, TFM_UNIT_PER_RAD, 14.0},
        {9, TFM_UNIT_PER_RAD, 1.0}, {10, TFM_UNIT_METRE, 0.03}, {11, TFM_UNIT_METRE, 0.06}, {12, TFM_UNIT_METRE, 0.2},
        {13, TFM_UNIT_METRE, 0.4}, {14, TFM_UNIT_METRE, 0.3}, {15, TFM_UNIT_NONE, 1.05}, {16, TFM_UNIT_S_PER_M, 0.01},
        {TFM_TABLE_ROLLING_RADIUS_SPEED, TFM_UNIT_METRE, 0.0087},
        {TFM_TABLE_FY_BRAKE_CURVE, TFM_UNIT_NONE, -0.02}, {TFM_TABLE_FY_DRIVE_CURVE, TFM_UNIT_NONE, 0.03}};
    for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) {
        const int curve = k[i].id >= 32;
        int ax3[3] = {l0, l1, curve ? l3 : l2};
        double vv[8];
        for (int e = 0; e < 8; e++) vv[e] = k[i].v * (1.0 + 0.05 * (double)(e & 3));
        if (lg_blob_add_table(m, k[i].id, k[i].unit, 10, 3, ax3, vv) != 0) return 3;
    }
    if (lg_blob_finish(m, &out, &n) != 0) return 4;
    put("optional", out, n, 0);
    return 0;
}
