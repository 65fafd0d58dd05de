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
 * The trilinear sums have the portable C form on every target but the
 * Cortex-M4, where SMLAD is kept for the stack bound (tfm_estimator_sums.h
 * says why and what it measured); the x86-64 SSE2 form (PMADDWD, measured at
 * 6.7 % of the host step: under the 15 % a target form must pay) and its
 * fields of tfm_est_tables_t were removed (issue 18: one struct layout on
 * every target).  Every sum is converted once to the
 * table's value in Q16.16 (est_sum_q16, constants from init), the step's
 * phases read the values.
 */
#include <stddef.h>
#include <string.h>

#include "tfm_estimator_priv.h"
#include "tfm_estimator_sums.h"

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

/* The axes of every table seen so far, by axis slot (TFM_EST_AXIS_*). */
typedef struct {
    tfm_blob_axis_t axis[TFM_EST_AXIS_COUNT];
    uint32_t have[TFM_EST_AXIS_COUNT];
} est_axes_seen_t;

/* The three axes of table t (id; curve: its third axis is a slip axis):
 * quantity and unit, and the same breakpoints as every other table on that
 * axis slot; the loop stops at the first error. */
static tfm_est_status_t table_axes(const tfm_blob_t *blob, const tfm_blob_table_t *t, uint32_t id,
                                   uint32_t curve, est_axes_seen_t *sn, tfm_est_detail_t *detail)
{
    static const uint32_t k_scalar_qty[3] = {TFM_QTY_VERTICAL_LOAD, TFM_QTY_ROAD_FRICTION,
                                             TFM_QTY_PRESSURE};
    static const uint32_t k_scalar_unit[3] = {TFM_UNIT_NEWTON, TFM_UNIT_NONE, TFM_UNIT_KPA};
    tfm_est_status_t st = TFM_EST_OK;
    for (uint32_t k = 0u; (k < 3u) && (st == TFM_EST_OK); k++) {
        tfm_blob_axis_t ax;
        uint32_t qty = k_scalar_qty[k];
        uint32_t unit = k_scalar_unit[k];
        uint32_t aslot = k;
        if ((curve != 0u) && (k == 2u)) {
            uint32_t angle = (uint32_t)((id == (uint32_t)TFM_TABLE_MUY_CURVE) ||
                                        (id == (uint32_t)TFM_TABLE_TRAIL_CURVE));
            qty = (angle != 0u) ? (uint32_t)TFM_QTY_SLIP_ANGLE : (uint32_t)TFM_QTY_SLIP_RATIO;
            unit = (angle != 0u) ? (uint32_t)TFM_UNIT_RAD : (uint32_t)TFM_UNIT_NONE;
            aslot = (angle != 0u) ? (uint32_t)TFM_EST_AXIS_SLIP_ANGLE
                                  : (uint32_t)TFM_EST_AXIS_SLIP_RATIO;
        }
        if ((tfm_blob_axis(blob, t->axis_index[k], &ax) != 0) || (ax.quantity != qty) ||
            (ax.unit != unit)) {
            st = fail(detail, TFM_EST_ERR_TABLE_AXIS, id, k);
        } else if (sn->have[aslot] == 0u) {
            sn->axis[aslot] = ax;
            sn->have[aslot] = 1u;
        } else if (same_axis(&sn->axis[aslot], &ax) == 0) {
            st = fail(detail, TFM_EST_ERR_AXIS_MISMATCH, id, k);
        } else {
            /* shared axis, same breakpoints */
        }
    }
    return st;
}

tfm_est_status_t tfm_est_parse_tables(tfm_est_tables_t *set, const tfm_blob_t *blob,
                                      const tfm_est_config_t *cfg, tfm_est_detail_t *detail)
{
    /* ids of the optional tables, in the order of tfm_est_tables_t.opt_data */
    static const uint32_t k_opt_id[TFM_EST_OPT_TABLES] = {
        TFM_TABLE_ROLLING_RADIUS_SPEED, TFM_TABLE_FY_BRAKE_CURVE, TFM_TABLE_FY_DRIVE_CURVE, TFM_TABLE_SLIDE_TURN
    };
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
    est_axes_seen_t ax_seen;
    const tfm_blob_axis_t *seen = ax_seen.axis;
    const uint32_t *have = ax_seen.have;
    uint32_t need = required_slots(cfg);
    tfm_est_status_t st = TFM_EST_OK;

    (void)memset(set, 0, sizeof *set);
    (void)memset(&ax_seen, 0, sizeof ax_seen);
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
            st = table_axes(blob, &t, id, (uint32_t)(slot >= 16u), &ax_seen, detail);
            if (st == TFM_EST_OK) {
                set->data[slot] = t.data;
                set->shift[slot] = (int8_t)(16 - (int32_t)t.frac_bits);
            }
        }
    }
    /* the optional tables (tfm_tables.h): checked like the others when the
     * blob has them, else NULL (their terms are then 0; SLIDE_TURN's the
     * table model's default share) */
    for (uint32_t k = 0u; (k < TFM_EST_OPT_TABLES) && (st == TFM_EST_OK); k++) {
        static const uint8_t k_opt_unit[TFM_EST_OPT_TABLES] = {TFM_UNIT_METRE, TFM_UNIT_NONE, TFM_UNIT_NONE,
                                                               TFM_UNIT_NONE};
        tfm_blob_table_t t;
        uint32_t id = k_opt_id[k];
        if (tfm_blob_find_table(blob, id, &t) != 0) {
            /* absent */
        } else if (t.dims != 3u) {
            st = fail(detail, TFM_EST_ERR_TABLE_DIMS, id, 0u);
        } else if (t.unit != (uint32_t)k_opt_unit[k]) {
            st = fail(detail, TFM_EST_ERR_TABLE_UNIT, id, 0u);
        } else if (t.frac_bits == 0u) {
            st = fail(detail, TFM_EST_ERR_TABLE_QFORMAT, id, 0u);
        } else {
            /* curves over |kappa|: FY_BRAKE_CURVE, FY_DRIVE_CURVE; the others scalar */
            st = table_axes(blob, &t, id, (uint32_t)((k == 1u) || (k == 2u)), &ax_seen, detail);
            if (st == TFM_EST_OK) {
                set->opt_data[k] = t.data;
                set->opt_shift[k] = (int8_t)(16 - (int32_t)t.frac_bits);
            }
        }
    }
    if ((st == TFM_EST_OK) && ((set->opt_data[1] == NULL) != (set->opt_data[2] == NULL))) {
        /* the braking and driving curves of the zero-slip-angle force come as a pair */
        st = fail(detail, TFM_EST_ERR_MISSING_TABLE,
                  (set->opt_data[1] == NULL) ? k_opt_id[1] : k_opt_id[2], 0u);
    }
    if ((st == TFM_EST_OK) && (cfg->model == (uint32_t)TFM_EST_MODEL_TABLE) && (set->opt_data[3] != NULL)) {
        /* the table model reads no MU_STATIC: SLIDE_TURN is summed in its
         * slot (EST_SLT), by the same loop as the scalar tables */
        set->data[EST_SLT] = set->opt_data[3];
        set->shift[EST_SLT] = set->opt_shift[3];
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
            if ((slot == EST_SLOT(TFM_TABLE_ROLLING_RADIUS)) || (slot == EST_RRS)) {
                r = 0u;   /* the sum is kept (tfm_est_scalar_q; EST_RRS: ROLLING_RADIUS_SPEED, opt_shift[0]) */
            }
            const est_shift_k_t c = est_rsh_consts(r);
            set->sum_rsh[slot] = (uint8_t)c.n;
            set->sum_round[slot] = c.a;
            set->sum_bias[slot] = c.b;
        }
        for (uint32_t a = 0u; a < 3u; a++) {
            const est_shift_k_t c = est_shift_consts((int32_t)set->axis_shift[a]);
            set->in_left[a] = (uint8_t)c.left;
            set->in_sh[a] = (uint8_t)c.n;
            set->in_a[a] = c.a;
            set->in_b[a] = c.b;
        }
    } else {
        (void)memset(set, 0, sizeof *set);
    }
    return st;
}

/* Scalar slots of the tables every configuration needs (ids 1..10). */
#define EST_ALWAYS_SLOTS 10u

void tfm_est_scalars(const tfm_est_tables_t *set, const tfm_prelookup_t *p_pressure,
                     est_wheel_work_t *wk)
{
    const est_lm_cell_t *lm = &wk->lm;
    int32_t *raw = wk->raw;
    const uint32_t n2 = set->n_pressure;
    const uint32_t s0 = set->n_mu * n2;
    const uint32_t base = ((uint32_t)lm->row * n2) + p_pressure->index;
    /* the load x mu weights split by the pressure fraction (every pair sums
     * to its 2-D weight: exact total), in the form of the build's sums */
    est_cell_form_t cf;
    est_cell_form(lm, p_pressure->fraction, &cf);

    /* exact int32 sums (|value x weight| <= 2^15 x 2^15, weights sum to
     * 2^15): any order of the terms gives the same bits.  Slots 0..9
     * (ids 1..10) are required by every configuration (required_slots), so
     * present in any initialized set: no test.  Both loops unrolled (gcc's
     * pragma; other compilers ignore it): each slot's table pointer and
     * conversion constants become fixed offsets, no loop counter competes
     * for the registers of the weights and offsets */
#pragma GCC unroll 10
    for (uint32_t slot = 0u; slot < EST_ALWAYS_SLOTS; slot++) {
        raw[slot] = est_sum_q16(set, slot, est_cell_sum(set->data[slot], base, n2, s0, &cf));
    }
#pragma GCC unroll 6
    for (uint32_t slot = EST_ALWAYS_SLOTS; slot < EST_SCALAR_SLOTS; slot++) {
        /* slot 10 (HALF_LENGTH, not read by the step): ROLLING_RADIUS_SPEED;
         * slot 14 (MU_STATIC) of the table model: SLIDE_TURN (EST_SLT) */
        const int16_t *d = (slot == EST_RRS) ? set->opt_data[0] : set->data[slot];
        int32_t s = 0;
        if (d != NULL) {            /* the configuration's tables: constant per blob */
            s = est_sum_q16(set, slot, est_cell_sum(d, base, n2, s0, &cf));
        }
        raw[slot] = s;
    }
}
