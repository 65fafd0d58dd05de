/**
 * @file hs_can_io.c
 * @brief Sensor -> CAN input frames, CAN output frames -> estimates; see hs_can_io.h.
 */
#include "hs_can_io.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tfm_can_e2e.h"
#include "tfm_can_msgs.h"

static const tfm_can_signal_t *find_signal(const tfm_can_message_t *m, const char *name)
{
    for (int i = 0; i < m->signal_count; i++) {
        if (strcmp(m->signals[i].name, name) == 0) {
            return &m->signals[i];
        }
    }
    return NULL;
}

static void put(uint8_t *data, const tfm_can_message_t *m, const char *name, double value)
{
    const tfm_can_signal_t *sig = find_signal(m, name);
    if (sig == NULL) {
        return;
    }
    const double scaled = value * pow(10.0, sig->phys_exp);
    const double lim = 9.0e15;
    const int64_t phys = (int64_t)llround(fmax(-lim, fmin(lim, scaled)));
    tfm_can_signal_put(data, sig, tfm_can_signal_encode(sig, phys));
}

double hs_can_signal_value(int msg, const char *name, const uint8_t *data)
{
    const tfm_can_message_t *m = &tfm_can_messages[msg];
    const tfm_can_signal_t *sig = find_signal(m, name);
    if (sig == NULL) {
        return NAN;
    }
    const int64_t phys = tfm_can_signal_decode(sig, tfm_can_signal_get(data, sig));
    return (double)phys / pow(10.0, sig->phys_exp);
}

static const char *const WHEEL_SUFFIX[HS_WHEELS] = {"FL", "FR", "RL", "RR"};

void hs_can_encode_input(hs_can_tx_t *tx, int i, const hs_sensors_t *s, tfm_can_frame_t *f)
{
    const tfm_can_message_t *m = &tfm_can_messages[i];
    char name[32];
    memset(f, 0, sizeof *f);
    f->id = m->frame_id;
    f->len = m->length;
    uint8_t *d = f->data;
    switch (i) {
    case TFM_CAN_WHEEL_SPEED_FRONT_INDEX:
    case TFM_CAN_WHEEL_SPEED_REAR_INDEX:
        for (int k = 0; k < 2; k++) {
            const int w = (i == TFM_CAN_WHEEL_SPEED_FRONT_INDEX ? 0 : 2) + k;
            snprintf(name, sizeof name, "Omega%s", WHEEL_SUFFIX[w]);
            put(d, m, name, s->wheel_omega_rps[w]);
            snprintf(name, sizeof name, "Qual%s", WHEEL_SUFFIX[w]);
            put(d, m, name, 3.0);
        }
        break;
    case TFM_CAN_VEHICLE_MOTION_INDEX:
        put(d, m, "QualMotion", 3.0);
        put(d, m, "QualSteer", 3.0);
        put(d, m, "VehicleSpeed", s->vehicle_speed_mps);
        put(d, m, "YawRate", s->yaw_rate_rps);
        put(d, m, "SteerAngle", s->steer_rad);
        break;
    case TFM_CAN_ACCEL_INDEX:
        put(d, m, "QualAx", 3.0);
        put(d, m, "QualAy", 3.0);
        put(d, m, "LongAccel", s->long_accel_mps2);
        put(d, m, "LatAccel", s->lat_accel_mps2);
        put(d, m, "QualVy", 3.0);
        put(d, m, "LatSpeed", s->lateral_speed_mps);
        break;
    case TFM_CAN_WHEEL_LOADS_INDEX:
        put(d, m, "QualLoad", 3.0);
        put(d, m, "LoadSource", 1.0);
        for (int w = 0; w < HS_WHEELS; w++) {
            snprintf(name, sizeof name, "Fz%s", WHEEL_SUFFIX[w]);
            put(d, m, name, s->fz_n[w]);
        }
        break;
    case TFM_CAN_ROAD_MU_WHEELS_INDEX:
        for (int w = 0; w < HS_WHEELS; w++) {
            snprintf(name, sizeof name, "QualMu%s", WHEEL_SUFFIX[w]);
            put(d, m, name, 3.0);
            snprintf(name, sizeof name, "Mu%s", WHEEL_SUFFIX[w]);
            put(d, m, name, s->road_mu_wheel[w]);
        }
        break;
    default: /* TFM_CAN_ROAD_TIRE_INDEX */
        put(d, m, "QualMu", 3.0);
        put(d, m, "QualPressure", 3.0);
        put(d, m, "MuRoad", s->road_mu);
        for (int w = 0; w < HS_WHEELS; w++) {
            snprintf(name, sizeof name, "Pressure%s", WHEEL_SUFFIX[w]);
            put(d, m, name, s->pressure_kpa[w]);
        }
        break;
    }
    tfm_can_e2e_protect(d, m->data_id, tx->counter[i]);
    tx->counter[i] = (uint8_t)((tx->counter[i] + 1u) % TFM_CAN_E2E_COUNTER_MOD);
}

int hs_can_encode_inputs(hs_can_tx_t *tx, uint32_t cycle, const hs_sensors_t *s, tfm_can_frame_t out[1])
{
    const int slot = (int)(cycle % 10u);
    if (slot >= HS_CAN_INPUT_MESSAGES) {
        return 0;
    }
    if (slot == (int)TFM_CAN_ROAD_MU_WHEELS_INDEX && !s->road_mu_wheel_valid) {
        return 0; /* a vehicle without per-wheel friction: the ECU falls back to MuRoad */
    }
    hs_can_encode_input(tx, slot, s, &out[0]);
    return 1;
}

int hs_can_decode_output(const tfm_can_frame_t *f, hs_estimates_t *est)
{
    const int forces0 = (int)TFM_CAN_FORCES_FL_INDEX, limits0 = (int)TFM_CAN_LIMITS_FL_INDEX;
    const int drive = (int)TFM_CAN_DRIVE_LIMITS_INDEX;
    int msg = -1;
    for (int i = forces0; i <= drive; i++) {
        if (tfm_can_messages[i].frame_id == f->id) {
            msg = i;
        }
    }
    if (msg < 0 || f->len != 8u) {
        return 0;
    }
    if (!tfm_can_e2e_crc_ok(tfm_can_messages[msg].data_id, f->data)) {
        return -1;
    }
    if (msg == drive) {
        for (int w = 0; w < HS_WHEELS; w++) {
            char name[32];
            snprintf(name, sizeof name, "FxMaxDrive%s", WHEEL_SUFFIX[w]);
            est->max_fx_drive_n[w] = hs_can_signal_value(msg, name, f->data);
        }
        return 1;
    }
    const int is_limits = msg >= limits0;
    const int w = msg - (is_limits ? limits0 : forces0);
    const unsigned status = (unsigned)hs_can_signal_value(msg, "Status", f->data);
    est->status[w] = status;
    est->valid[w] = status == 2u || status == 3u; /* Valid, Degraded */
    if (!is_limits) {
        est->fx_n[w] = hs_can_signal_value(msg, "Fx", f->data);
        est->fy_n[w] = hs_can_signal_value(msg, "Fy", f->data);
        est->mz_nm[w] = hs_can_signal_value(msg, "Mz", f->data);
        est->utilization[w] = hs_can_signal_value(msg, "Utilization", f->data);
    } else {
        est->max_fx_brake_n[w] = hs_can_signal_value(msg, "FxMaxBrake", f->data);
        est->max_fy_n[w] = hs_can_signal_value(msg, "FyMax", f->data);
        est->peak_slip_brake[w] = hs_can_signal_value(msg, "SlipPeakBrake", f->data);
        est->peak_slip_drive[w] = hs_can_signal_value(msg, "SlipPeakDrive", f->data);
    }
    return 1;
}
