/* host_sim/hs_can_io.c: the simulator's sensor -> input frame side, for the
 * per-wheel road friction message TFM_RoadMuWheels (slot 6 of the 10 ms
 * schedule, sent only when hs_sensors_t.road_mu_wheel_valid is set). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "hs_can_io.h"
#include "tfm_can_e2e.h"
#include "tfm_can_msgs.h"

static void sensors(hs_sensors_t *s, int per_wheel)
{
    memset(s, 0, sizeof *s);
    s->road_mu = 0.2;
    s->road_mu_wheel[0] = 1.0;
    s->road_mu_wheel[1] = 0.2;
    s->road_mu_wheel[2] = 0.9013; /* rounds to 0.902 (raw 451) */
    s->road_mu_wheel[3] = 2.5;    /* saturates at 2.0 */
    s->road_mu_wheel_valid = per_wheel;
}

static void mu_wheels_sent_in_slot_6_only_when_valid(void **state)
{
    (void)state;
    hs_can_tx_t tx;
    memset(&tx, 0, sizeof tx);
    hs_sensors_t s;
    tfm_can_frame_t f;
    sensors(&s, 0);
    for (uint32_t c = 0; c < 20u; c++) {
        const int n = hs_can_encode_inputs(&tx, c, &s, &f);
        assert_int_equal(n, (c % 10u) < 6u ? 1 : 0);
    }
    assert_int_equal(tx.counter[TFM_CAN_ROAD_MU_WHEELS_INDEX], 0);
    sensors(&s, 1);
    for (uint32_t c = 0; c < 20u; c++) {
        const int n = hs_can_encode_inputs(&tx, c, &s, &f);
        assert_int_equal(n, (c % 10u) < 7u ? 1 : 0);
        if ((c % 10u) == 6u) {
            assert_int_equal(f.id, 0x0C2u);
            assert_int_equal(f.len, 8u);
            assert_true(tfm_can_e2e_crc_ok(TFM_CAN_ROAD_MU_WHEELS_DATA_ID, f.data));
            assert_int_equal(tfm_can_e2e_counter(f.data), c / 10u); /* 0, then 1 */
            tfm_can_road_mu_wheels_t m;
            assert_int_equal(tfm_can_road_mu_wheels_unpack(&m, f.data, 8u), 0);
            assert_int_equal(m.mu_fl, 500);
            assert_int_equal(m.mu_fr, 100);
            assert_int_equal(m.mu_rl, 451);
            assert_int_equal(m.mu_rr, 1000);
            assert_int_equal(m.qual_mu_fl, 3);
            assert_int_equal(m.qual_mu_fr, 3);
            assert_int_equal(m.qual_mu_rl, 3);
            assert_int_equal(m.qual_mu_rr, 3);
            assert_true(fabs(hs_can_signal_value(TFM_CAN_ROAD_MU_WHEELS_INDEX, "MuRL", f.data) - 0.902) < 1e-12);
        }
    }
    /* the vehicle-wide value is in TFM_RoadTire either way */
    hs_can_encode_input(&tx, TFM_CAN_ROAD_TIRE_INDEX, &s, &f);
    assert_true(fabs(hs_can_signal_value(TFM_CAN_ROAD_TIRE_INDEX, "MuRoad", f.data) - 0.2) < 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(mu_wheels_sent_in_slot_6_only_when_valid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
