/**
 * @file tfm_estimator_tables.c
 * @brief The estimator's view of a calibration blob: checks that the blob
 *        holds every table the configuration needs (tfm_tables.h: ids, axes,
 *        units), records pointers and Q formats, and computes the shared
 *        trilinear cell of the scalar tables.
 *
 * Implements no published equation (multilinear interpolation on the grid:
 * the weights of the 8 corners are products of the per-axis fractions, made
 * to sum to exactly 2^15 so a constant table interpolates exactly).
 *
 * The trilinear sums come in three forms with identical results (exact int32
 * sums, any order of the terms): Cortex-M4 DSP (SMLAD on the pressure pairs;
 * host = M4 digests of tests/target), x86-64 SSE2 (PMADDWD on the same pairs
 * of four tables at once: 4.3x fewer instructions than the portable sums on
 * the host build, -6.7 % of the estimator step) and the portable C sums for
 * every other target (TFM_EST_PORTABLE_SUMS forces them;
 * tests/core/test_tfm_estimator_sums.c compares them with the form of the
 * build on every cell corner and 10^6 random cells).  Each form converts
 * every sum once to the table's value in Q16.16 (est_sum_q16, constants
 * from init), the step's phases read the values.
 */
#include <stddef.h>
#include <string.h>

#include "tfm_estimator_priv.h"
#include "tfm_estimator_sums.h"

#if defined(__SSE2__) && defined(__GNUC__)
/* slot of each lane of the x86-64 sums' four groups (tfm_est_tables_t.sum_data) */
static const uint8_t EST_SUMS_ORDER[16] = {0u, 1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 9u, 11u, 12u, 13u, 14u, 15u, 15u};
#endif

const char *tfm_est_table_name(uint32_t table_id)
{
    /* block scope (MISRA 8.9), still one const object in .rodata */
    static const char *const k_table_name[TFM_EST_TABLE_SLOTS] = {
        "MU_PEAK_BRAKE", "MU_PEAK_DRIVE", "MU_PEAK_LATERAL", "SLIP_PEAK_BRAKE",
        "SLIP_PEAK_DRIVE", "ALPHA_PEAK", "CX_NORM", "CY_NORM", "CGAMMA_NORM", "TRAIL",
        "HALF_LENGTH", "RELAX_X", "RELAX_Y", "ROLLING_RADIUS", "MU_STATIC",
        "FRICTION_DECAY", "MUX_BRAKE_CURVE", "MUX_DRIVE_CURVE", "MUY_CURVE", "TRAIL_CURVE"
    };
    const char *name = "unknown";
    if ((table_id >= (uint32_t)TFM_TABLE_SET_SCALAR_FIRST) &&
        (table_id <= (uint32_t)TFM_TABLE_SET_SCALAR_LAST)) {
        name = k_table_name[table_id - 1u];
    } else if ((table_id >= (uint32_t)TFM_TABLE_SET_CURVE_FIRST) &&
               (table_id <= (uint32_t)TFM_TABLE_SET_CURVE_LAST)) {
        name = k_table_name[table_id - 32u + 16u];
    } else {
        /* unknown id */
    }
    return name;
}

/** Tables a configuration needs, as a bit mask over slots. */
static uint32_t required_slots(const tfm_est_config_t *cfg)
{
    uint32_t m = 0u;
    for (uint32_t id = 1u; id <= 10u; id++) {   /* peaks, slips, stiffnesses, trail */
        m |= (uint32_t)1u << EST_SLOT(id);
    }
    uint32_t table_radius = 0u;
    for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
        table_radius |= (uint32_t)(cfg->rolling_radius_q28[w] == 0);
    }
    if (table_radius != 0u) {
        m |= (uint32_t)1u << EST_SLOT(TFM_TABLE_ROLLING_RADIUS);
    }
    if (cfg->relaxation != 0u) {
        m |= ((uint32_t)1u << EST_SLOT(TFM_TABLE_RELAX_X)) |
             ((uint32_t)1u << EST_SLOT(TFM_TABLE_RELAX_Y));
    }
    if (cfg->model == (uint32_t)TFM_EST_MODEL_TABLE) {
        for (uint32_t id = 32u; id <= 35u; id++) {
            m |= (uint32_t)1u << EST_SLOT(id);
        }
    } else {
        m |= (uint32_t)1u << EST_SLOT(TFM_TABLE_MU_STATIC);
    }
    /* every model: the peaks' sliding-speed friction (est_wheel_speed) */
    m |= (uint32_t)1u << EST_SLOT(TFM_TABLE_FRICTION_DECAY);
    return m;
}

static uint32_t slot_id(uint32_t slot)
{
    uint32_t id = slot + 1u;          /* scalar tables: ids 1..16 */
    if (slot >= 16u) {
        id = slot + 16u;              /* curves: slot - 16 + 32 */
    }
    return id;
}

/* Same breakpoints (content) on two axes of one blob. */
static int32_t same_axis(const tfm_blob_axis_t *a, const tfm_blob_axis_t *b)
{
    int32_t same = 0;
    if ((a->axis.length == b->axis.length) && (a->frac_bits == b->frac_bits) &&
        (memcmp(a->axis.breakpoints, b->axis.breakpoints,
                (size_t)a->axis.length * sizeof(int32_t)) == 0)) {
        same = 1;
    }
    return same;
}

static tfm_est_status_t fail(tfm_est_detail_t *detail, tfm_est_status_t st,
                             uint32_t id, uint32_t axis)
{
    if (detail != NULL) {
        detail->table_id = id;
        detail->axis = axis;
        detail->field = 0u;
    }
    return st;
}

tfm_est_status_t tfm_est_parse_tables(tfm_est_tables_t *set, const tfm_blob_t *blob,
                                      const tfm_est_config_t *cfg, tfm_est_detail_t *detail)
{
    static const uint32_t k_scalar_qty[3] = {TFM_QTY_VERTICAL_LOAD, TFM_QTY_ROAD_FRICTION,
                                             TFM_QTY_PRESSURE};
    static const uint32_t k_scalar_unit[3] = {TFM_UNIT_NEWTON, TFM_UNIT_NONE, TFM_UNIT_KPA};
    static const int32_t k_input_frac[TFM_EST_AXIS_COUNT] = {12, 16, 16, 16, 16};
    /* Expected unit of each table slot (0 = slot unused by the table set). */
    static const uint8_t k_table_unit[TFM_EST_TABLE_SLOTS] = {
        TFM_UNIT_NONE, TFM_UNIT_NONE, TFM_UNIT_NONE,     /* MU_PEAK_BRAKE/DRIVE/LATERAL */
        TFM_UNIT_NONE, TFM_UNIT_NONE, TFM_UNIT_RAD,      /* SLIP_PEAK_BRAKE/DRIVE, ALPHA_PEAK */
        TFM_UNIT_NONE, TFM_UNIT_PER_RAD, TFM_UNIT_PER_RAD, /* CX, CY, CGAMMA */
        TFM_UNIT_METRE, TFM_UNIT_METRE,                  /* TRAIL, HALF_LENGTH */
        TFM_UNIT_METRE, TFM_UNIT_METRE, TFM_UNIT_METRE,  /* RELAX_X, RELAX_Y, ROLLING_RADIUS */
        TFM_UNIT_NONE, TFM_UNIT_S_PER_M,                 /* MU_STATIC, FRICTION_DECAY */
        TFM_UNIT_NONE, TFM_UNIT_NONE, TFM_UNIT_NONE, TFM_UNIT_METRE /* curves 32..35 */
    };
    tfm_blob_axis_t seen[TFM_EST_AXIS_COUNT];
    uint32_t have[TFM_EST_AXIS_COUNT] = {0u, 0u, 0u, 0u, 0u};
    uint32_t need = required_slots(cfg);
    tfm_est_status_t st = TFM_EST_OK;

    (void)memset(set, 0, sizeof *set);
    (void)memset(seen, 0, sizeof seen);
    for (uint32_t slot = 0u; (slot < TFM_EST_TABLE_SLOTS) && (st == TFM_EST_OK); slot++) {
        tfm_blob_table_t t;
        uint32_t id = slot_id(slot);
        if ((need & ((uint32_t)1u << slot)) == 0u) {
            /* not needed by this configuration: data stays NULL */
        } else if (tfm_blob_find_table(blob, id, &t) != 0) {
            st = fail(detail, TFM_EST_ERR_MISSING_TABLE, id, 0u);
        } else if (t.dims != 3u) {
            st = fail(detail, TFM_EST_ERR_TABLE_DIMS, id, 0u);
        } else if (t.unit != (uint32_t)k_table_unit[slot]) {
            st = fail(detail, TFM_EST_ERR_TABLE_UNIT, id, 0u);
        } else if ((slot < 16u) && (t.frac_bits == 0u)) {
            st = fail(detail, TFM_EST_ERR_TABLE_QFORMAT, id, 0u);
        } else {
            /* the three axes; the loop stops at the first error (st) */
            for (uint32_t k = 0u; (k < 3u) && (st == TFM_EST_OK); k++) {
                tfm_blob_axis_t ax;
                uint32_t qty = k_scalar_qty[k];
                uint32_t unit = k_scalar_unit[k];
                uint32_t aslot = k;
                if ((slot >= 16u) && (k == 2u)) {
                    uint32_t angle = (uint32_t)((id == (uint32_t)TFM_TABLE_MUY_CURVE) ||
                                                (id == (uint32_t)TFM_TABLE_TRAIL_CURVE));
                    qty = (angle != 0u) ? (uint32_t)TFM_QTY_SLIP_ANGLE : (uint32_t)TFM_QTY_SLIP_RATIO;
                    unit = (angle != 0u) ? (uint32_t)TFM_UNIT_RAD : (uint32_t)TFM_UNIT_NONE;
                    aslot = (angle != 0u) ? (uint32_t)TFM_EST_AXIS_SLIP_ANGLE
                                          : (uint32_t)TFM_EST_AXIS_SLIP_RATIO;
                }
                if ((tfm_blob_axis(blob, t.axis_index[k], &ax) != 0) || (ax.quantity != qty) ||
                    (ax.unit != unit)) {
                    st = fail(detail, TFM_EST_ERR_TABLE_AXIS, id, k);
                } else if (have[aslot] == 0u) {
                    seen[aslot] = ax;
                    have[aslot] = 1u;
                } else if (same_axis(&seen[aslot], &ax) == 0) {
                    st = fail(detail, TFM_EST_ERR_AXIS_MISMATCH, id, k);
                } else {
                    /* shared axis, same breakpoints */
                }
            }
            if (st == TFM_EST_OK) {
                set->data[slot] = t.data;
                set->shift[slot] = (int8_t)(16 - (int32_t)t.frac_bits);
            }
        }
    }
    if (st == TFM_EST_OK) {
        for (uint32_t a = 0u; a < TFM_EST_AXIS_COUNT; a++) {
            if (have[a] != 0u) {
                set->axis[a] = seen[a].axis;
                set->axis_shift[a] = (int8_t)((int32_t)seen[a].frac_bits - k_input_frac[a]);
            }
        }
        set->n_mu = set->axis[TFM_EST_AXIS_MU].length;
        set->n_pressure = set->axis[TFM_EST_AXIS_PRESSURE].length;
        set->n_sr = set->axis[TFM_EST_AXIS_SLIP_RATIO].length;
        set->n_sa = set->axis[TFM_EST_AXIS_SLIP_ANGLE].length;
        {
            int32_t lo = set->axis[TFM_EST_AXIS_MU].breakpoints[0];
            set->inv_mu_lo_q16 = (lo > 0)
                ? est_div_u(65536u, (uint32_t)lo, (int32_t)seen[TFM_EST_AXIS_MU].frac_bits)
                : INT32_MAX;
        }
        set->crc = blob->crc;
        for (uint32_t slot = 0u; slot < EST_SCALAR_SLOTS; slot++) {
            const int32_t rs = 15 - (int32_t)set->shift[slot];
            uint32_t r = (uint32_t)rs & 31u;
            if (slot == EST_SLOT(TFM_TABLE_ROLLING_RADIUS)) {
                r = 0u;   /* the sum is kept (tfm_est_scalar_q) */
            }
            set->sum_rsh[slot] = (uint8_t)r;
            set->sum_round[slot] = 0x80000000u + ((1u << r) >> 1);
            set->sum_bias[slot] = 0x80000000u >> r;
        }
        for (uint32_t a = 0u; a < 3u; a++) {
            const int32_t sh = (int32_t)set->axis_shift[a];
            const uint32_t l = (uint32_t)est_clamp(sh, 0, 31);
            const uint32_t r = (uint32_t)est_clamp(-sh, 0, 31);
            if (sh >= 0) {
                set->in_left[a] = 1u;
                set->in_sh[a] = (uint8_t)l;
                set->in_a[a] = 0x7FFFFFFFu >> l;
                set->in_b[a] = (1u << l) - 1u;
            } else {
                set->in_left[a] = 0u;
                set->in_sh[a] = (uint8_t)r;
                set->in_a[a] = 0x80000000u + ((1u << r) >> 1);
                set->in_b[a] = 0x80000000u >> r;
            }
        }
#if defined(__SSE2__) && defined(__GNUC__)
        for (uint32_t k = 0u; k < 16u; k++) {
            const int16_t *d = set->data[EST_SUMS_ORDER[k]];
            set->sum_data[k] = (d != NULL) ? d : set->data[0];
            set->sum_keep[k] = (d != NULL) ? -1 : 0;
        }
#endif
    } else {
        (void)memset(set, 0, sizeof *set);
    }
    return st;
}

/* Scalar slots of the tables every configuration needs (ids 1..10). */
#define EST_ALWAYS_SLOTS 10u

/* x86-64 (SSE2 is part of the base ISA) with GCC / clang vector extensions
 * and builtins (no intrinsics header: the core includes only stdint / stddef
 * / string); never on the Cortex-M4 */
#if defined(__SSE2__) && defined(__GNUC__) && !defined(TFM_EST_PORTABLE_SUMS) && \
    !defined(EST_SUMS_DSP)
#define EST_SUMS_SSE2 1
typedef int32_t est_v4si __attribute__((vector_size(16)));
typedef int16_t est_v8hi __attribute__((vector_size(16)));

static inline int32_t est_load_pair(const int16_t *d, uint32_t byte_off)
{
    int32_t v;
    (void)memcpy(&v, (const uint8_t *)d + byte_off, 4u);
    return v;
}

/* Trilinear sums of four tables at once: lane i of each vector holds the
 * pressure pair of table i at one of the four (load, mu) corners; PMADDWD
 * multiplies the pairs by the packed negated weights and adds each pair (two
 * signed 16 x 16 products), four PADDD give the four sums (negated).  The
 * same exact integers as the plain sums (no partial sum leaves int32). */
static inline est_v4si est_sums4_sse2(const int16_t *const d[4], uint32_t b0, uint32_t oq, uint32_t ot,
                                      uint32_t ou, est_v4si wp, est_v4si wq, est_v4si wt, est_v4si wu)
{
    est_v4si vp = {est_load_pair(d[0], b0), est_load_pair(d[1], b0), est_load_pair(d[2], b0),
                   est_load_pair(d[3], b0)};
    est_v4si vq = {est_load_pair(d[0], b0 + oq), est_load_pair(d[1], b0 + oq),
                   est_load_pair(d[2], b0 + oq), est_load_pair(d[3], b0 + oq)};
    est_v4si vt = {est_load_pair(d[0], b0 + ot), est_load_pair(d[1], b0 + ot),
                   est_load_pair(d[2], b0 + ot), est_load_pair(d[3], b0 + ot)};
    est_v4si vu = {est_load_pair(d[0], b0 + ou), est_load_pair(d[1], b0 + ou),
                   est_load_pair(d[2], b0 + ou), est_load_pair(d[3], b0 + ou)};
    est_v4si acc = __builtin_ia32_pmaddwd128((est_v8hi)vp, (est_v8hi)wp);
    acc += __builtin_ia32_pmaddwd128((est_v8hi)vq, (est_v8hi)wq);
    acc += __builtin_ia32_pmaddwd128((est_v8hi)vt, (est_v8hi)wt);
    acc += __builtin_ia32_pmaddwd128((est_v8hi)vu, (est_v8hi)wu);
    return -acc;
}
#endif

void tfm_est_scalars(const tfm_est_tables_t *set, const tfm_prelookup_t *p_pressure,
                     est_wheel_work_t *wk)
{
    const est_lm_cell_t *lm = &wk->lm;
    int32_t *raw = wk->raw;
    const uint32_t n2 = set->n_pressure;
    const uint32_t s0 = set->n_mu * n2;
    const uint32_t base = ((uint32_t)lm->row * n2) + p_pressure->index;
    /* the load x mu weights split by the pressure fraction (every pair sums
     * to its 2-D weight: exact total) */
    est_cell_weights_t cw;
    est_cell_weights(lm, p_pressure->fraction, &cw);

    /* exact int32 sums (|value x weight| <= 2^15 x 2^15, weights sum to
     * 2^15): any order of the terms gives the same bits */
#if defined(EST_SUMS_DSP)
    /* Cortex-M4 DSP: SMLAD on the pressure pairs (tfm_estimator_sums.h) */
    est_cell_pairs_t pw;
    est_cell_pairs(&cw, &pw);
    const uint32_t oq = n2 * 2u;          /* byte offsets of the other rows */
    const uint32_t ot = s0 * 2u;
    const uint32_t ou = ot + oq;
    /* slots 0..9 (ids 1..10) are required by every configuration
     * (required_slots), so present in any initialized set: no test.  Both
     * loops unrolled (gcc's pragma; other compilers ignore it): each slot's
     * table pointer and conversion constants become fixed offsets, no loop
     * counter competes for the registers of the weights and offsets */
#pragma GCC unroll 10
    for (uint32_t slot = 0u; slot < EST_ALWAYS_SLOTS; slot++) {
        raw[slot] = est_sum_q16(set, slot, est_cell_sum_dsp(set->data[slot], base, oq, ot, ou, &pw));
    }
    raw[EST_ALWAYS_SLOTS] = 0;            /* HALF_LENGTH: not read by the step */
#pragma GCC unroll 5
    for (uint32_t slot = EST_ALWAYS_SLOTS + 1u; slot < EST_SCALAR_SLOTS; slot++) {
        const int16_t *d = set->data[slot];
        int32_t s = 0;
        if (d != NULL) {            /* the configuration's tables: constant per blob */
            s = est_sum_q16(set, slot, est_cell_sum_dsp(d, base, oq, ot, ou, &pw));
        }
        raw[slot] = s;
    }
#elif defined(EST_SUMS_SSE2)
    {
        const int32_t wp1 = (int32_t)est_pack16(-cw.c00, -cw.h00);
        const int32_t wq1 = (int32_t)est_pack16(-cw.c01, -cw.h01);
        const int32_t wt1 = (int32_t)est_pack16(-cw.c10, -cw.h10);
        const int32_t wu1 = (int32_t)est_pack16(-cw.c11, -cw.h11);
        const est_v4si wp = {wp1, wp1, wp1, wp1};
        const est_v4si wq = {wq1, wq1, wq1, wq1};
        const est_v4si wt = {wt1, wt1, wt1, wt1};
        const est_v4si wu = {wu1, wu1, wu1, wu1};
        const uint32_t b0 = base * 2u;
        const uint32_t oq = n2 * 2u;
        const uint32_t ot = s0 * 2u;
        const uint32_t ou = ot + oq;
        /* the tables in group order, absent ones as table 0 with a zero lane
         * mask (set by init: constant per blob); slot 10 is not read: 0 */
        const int16_t *const *grp = set->sum_data;
        est_v4si keep_a;
        est_v4si keep_b;
        (void)memcpy(&keep_a, &set->sum_keep[8], sizeof keep_a);
        (void)memcpy(&keep_b, &set->sum_keep[12], sizeof keep_b);
        const est_v4si r0 = est_sums4_sse2(&grp[0], b0, oq, ot, ou, wp, wq, wt, wu);
        const est_v4si r1 = est_sums4_sse2(&grp[4], b0, oq, ot, ou, wp, wq, wt, wu);
        const est_v4si r2 = est_sums4_sse2(&grp[8], b0, oq, ot, ou, wp, wq, wt, wu) & keep_a;
        const est_v4si r3 = est_sums4_sse2(&grp[12], b0, oq, ot, ou, wp, wq, wt, wu) & keep_b;
        (void)memcpy(&raw[0], &r0, sizeof r0);
        (void)memcpy(&raw[4], &r1, sizeof r1);
        raw[8] = r2[0];
        raw[9] = r2[1];
        raw[EST_ALWAYS_SLOTS] = 0;
        raw[11] = r2[2];
        raw[12] = r2[3];
        raw[13] = r3[0];
        raw[14] = r3[1];
        raw[15] = r3[2];
        /* each sum to Q16.16 (an absent slot's 0 stays 0) */
        for (uint32_t slot = 0u; slot < EST_SCALAR_SLOTS; slot++) {
            raw[slot] = est_sum_q16(set, slot, raw[slot]);
        }
    }
#else
    /* slots 0..9 (ids 1..10) are required by every configuration
     * (required_slots), so present in any initialized set: no test */
    for (uint32_t slot = 0u; slot < EST_ALWAYS_SLOTS; slot++) {
        raw[slot] = est_sum_q16(set, slot, est_cell_sum_c(&set->data[slot][base], n2, s0, &cw));
    }
    raw[EST_ALWAYS_SLOTS] = 0;            /* HALF_LENGTH: not read by the step */
    for (uint32_t slot = EST_ALWAYS_SLOTS + 1u; slot < EST_SCALAR_SLOTS; slot++) {
        const int16_t *d = set->data[slot];
        int32_t s = 0;
        if (d != NULL) {            /* the configuration's tables: constant per blob */
            s = est_sum_q16(set, slot, est_cell_sum_c(&d[base], n2, s0, &cw));
        }
        raw[slot] = s;
    }
#endif
}
