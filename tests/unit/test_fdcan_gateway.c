/* The MCU gateway's two FDCAN instances (hal/stm32g4/ig_fdcan.c, one driver
 * state per instance, as firmware/targets/stm32g4/main.c with IG_FW_GATEWAY
 * uses them on FDCAN1 and FDCAN2) under the CiA 402 gateway
 * (firmware/app/ig_gateway.h), on two fake register blocks and message RAMs
 * laid out as RM0440 says (ig_fdcan_regs.h). The test plays the hardware:
 * it puts received elements into an instance's RX FIFO 0 and reads what the
 * driver put into each instance's TX buffers. Checks that every frame lands
 * on the right instance: drive TPDOs forwarded up and handed to the app, the
 * controller's SYNC forwarded down after the cycle, its RPDO2 kept as the
 * command (never forwarded), the clamped RPDO2 sent on the drive instance,
 * SDO requests dropped. */
#include "firmware/app/ig_gateway.h"
#include "firmware/protocol/ig_cia402.h"
#include "hal/stm32g4/ig_fdcan.h"
#include "tests/harness/ig_test.h"

#include <string.h>

static ig_fdcan_regs regs1, regs2;
static ig_fdcan_msgram ram1, ram2;
static ig_fdcan d1, d2;
static ig_cia402_config cia;
static ig_gateway gw;

/* a HAL over one driver (the board's ops do the same on the MCU) */
static ig_status h_send(void *c, const ig_can_frame *f) { return ig_fdcan_send((ig_fdcan *)c, f); }
static ig_status h_recv(void *c, ig_can_frame *f) { return ig_fdcan_receive((ig_fdcan *)c, f); }
static ig_status h_filt(void *c, const ig_hal_can_filter *f, uint8_t n) { return ig_fdcan_set_filters((ig_fdcan *)c, f, n); }
static ig_status h_stat(void *c, ig_hal_can_status *s) { return ig_fdcan_get_status((ig_fdcan *)c, s); }
static uint64_t h_now(void *c) { (void)c; return 1000u; }
static ig_status h_unsup(void *c, uint32_t v) { (void)c; (void)v; return IG_E_UNSUPPORTED; }
static ig_status h_wait(void *c, ig_hal_tick *t) { (void)c; (void)t; return IG_E_UNSUPPORTED; }
static ig_status h_kick(void *c) { (void)c; return IG_E_UNSUPPORTED; }
static ig_status h_stop(void *c, bool a) { (void)c; (void)a; return IG_OK; }
static ig_status h_stopr(void *c, bool *a) { (void)c; (void)a; return IG_E_UNSUPPORTED; }
static const ig_hal_ops ops = {h_send, h_recv, h_filt, h_stat, h_now, h_unsup, h_wait, h_unsup, h_kick, h_stop, h_stopr};

/* the hardware's side of an acknowledge: the driver writes the get index
 * to RXF0A, the FIFO (one element here) is then empty. Run at every
 * unlock, i.e. after each of the driver's ring sections. */
#define NO_ACK 0xFFFFFFFFu
static void hw_step(void *ctx)
{
    ig_fdcan_regs *r = (ig_fdcan_regs *)ctx;
    if (r->RXF0A != NO_ACK) {
        r->RXF0S = 0u;
        r->RXF0A = NO_ACK;
    }
}

static void reset(ig_fdcan_regs *r, ig_fdcan_msgram *m, ig_fdcan *d)
{
    memset(r, 0, sizeof *r);
    memset(m, 0, sizeof *m);
    memset(d, 0, sizeof *d);
    r->CCCR = IG_FDCAN_CCCR_INIT; /* reset value (RM0440 CCCR) */
    r->TXFQS = 3u;                /* 3 free TX buffers, put index 0 */
    const ig_fdcan_config c = {170000000u, 1000000u, 800u, 0u, 0u, false, true};
    IG_CHECK_EQ_INT(ig_fdcan_init(d, r, m, &c), IG_OK);
    r->RXF0A = NO_ACK;
    d->unlock = hw_step;
    d->hook_ctx = r;
}

/* one received classic standard frame in RX FIFO 0, element 0 (RM0440 Rx
 * element: R0 id in 28:18, R1 DLC in 19:16) */
static void rx(ig_fdcan_regs *r, ig_fdcan_msgram *m, uint32_t id, uint8_t len, uint8_t b0)
{
    m->rx_fifo0[0][0] = id << 18;
    m->rx_fifo0[0][1] = (uint32_t)len << 16;
    m->rx_fifo0[0][2] = b0;
    m->rx_fifo0[0][3] = 0u;
    r->RXF0S = 1u; /* fill level 1, get index 0 */
}

/* the id the driver put into TX buffer 0 (or 0xFFFF if none was requested) */
static uint32_t tx_id(ig_fdcan_regs *r, ig_fdcan_msgram *m)
{
    return (r->TXBAR & 1u) ? ((m->tx_buffer[0][0] >> 18) & 0x7FFu) : 0xFFFFu;
}

static void tx_clear(ig_fdcan_regs *r)
{
    r->TXBAR = 0u;
    r->TXFQS = 3u;
}

static void setup(void)
{
    reset(&regs1, &ram1, &d1);
    reset(&regs2, &ram2, &d2);
    IG_CHECK_EQ_INT(ig_cia402_config_default(&cia, 6, 1, 1e4, 1e4), IG_OK);
    ig_cia402_config_supervise(&cia);
    const ig_hal h1 = {&ops, &d1}, h2 = {&ops, &d2};
    IG_CHECK_EQ_INT(ig_gateway_init(&gw, &h1, &h1, &h2, &cia), IG_OK);
}

static void test_drive_frames_up_and_to_the_app(void)
{
    setup();
    ig_hal app = ig_gateway_hal(&gw);
    rx(&regs2, &ram2, 0x281u, 8u, 0x11u); /* TPDO2 of node 1 on FDCAN2 */
    ig_can_frame f;
    IG_CHECK_EQ_INT(ig_hal_can_receive(&app, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x281u);
    IG_CHECK_EQ_U(f.data[0], 0x11u);
    IG_CHECK_EQ_U(tx_id(&regs1, &ram1), 0x281u); /* forwarded on FDCAN1 */
    IG_CHECK_EQ_U(tx_id(&regs2, &ram2), 0xFFFFu);
    IG_CHECK_EQ_U(gw.counters.up_forwarded, 1u);
    regs2.RXF0S = 0u;
    tx_clear(&regs1);
    /* an RPDO2 id on the drive segment: another sender, neither forwarded nor applied */
    rx(&regs2, &ram2, 0x302u, 4u, 0u);
    IG_CHECK_EQ_INT(ig_hal_can_receive(&app, &f), IG_E_EMPTY);
    IG_CHECK_EQ_U(gw.counters.drive_foreign, 1u);
    IG_CHECK_EQ_U(tx_id(&regs1, &ram1), 0xFFFFu);
}

static void test_controller_frames(void)
{
    setup();
    ig_hal app = ig_gateway_hal(&gw);
    ig_can_frame f;
    /* the controller's target velocity: the app's command, not forwarded */
    rx(&regs1, &ram1, 0x301u, 4u, 0x40u);
    IG_CHECK_EQ_INT(ig_hal_can_receive(&app, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x301u);
    IG_CHECK_EQ_U(tx_id(&regs2, &ram2), 0xFFFFu);
    regs1.RXF0S = 0u;
    /* an SDO request: dropped */
    rx(&regs1, &ram1, 0x601u, 8u, 0x40u);
    IG_CHECK_EQ_INT(ig_hal_can_receive(&app, &f), IG_E_EMPTY);
    IG_CHECK_EQ_U(gw.counters.ctl_dropped, 1u);
    IG_CHECK_EQ_U(tx_id(&regs2, &ram2), 0xFFFFu);
    /* a controlword: forwarded to FDCAN2 at once */
    rx(&regs1, &ram1, 0x201u, 2u, 0x0Fu);
    IG_CHECK_EQ_INT(ig_hal_can_receive(&app, &f), IG_E_EMPTY);
    IG_CHECK_EQ_U(tx_id(&regs2, &ram2), 0x201u);
    tx_clear(&regs2);
    /* the SYNC: to the app now, to the drives after the cycle's clamped RPDO2 */
    rx(&regs1, &ram1, 0x080u, 0u, 0u);
    IG_CHECK_EQ_INT(ig_hal_can_receive(&app, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x080u);
    IG_CHECK_EQ_U(tx_id(&regs2, &ram2), 0xFFFFu);
    ig_can_frame clamped;
    IG_CHECK_EQ_INT(ig_cia402_encode_target_velocity(&cia, 0, 0.1f, &clamped), IG_OK);
    IG_CHECK_EQ_INT(ig_hal_can_send(&app, &clamped), IG_OK);
    IG_CHECK_EQ_U(tx_id(&regs2, &ram2), 0x301u); /* the clamped command on FDCAN2 */
    IG_CHECK_EQ_U(tx_id(&regs1, &ram1), 0xFFFFu);
    tx_clear(&regs2);
    ig_gateway_end_cycle(&gw);
    IG_CHECK_EQ_U(tx_id(&regs2, &ram2), 0x080u);
    IG_CHECK_EQ_U(gw.counters.syncs, 1u);
    /* the monitor's native STATUS goes to the controller instance */
    tx_clear(&regs2);
    ig_can_frame st;
    memset(&st, 0, sizeof st);
    st.id = 0x100u;
    st.len = 8u;
    IG_CHECK_EQ_INT(ig_hal_can_send(&app, &st), IG_OK);
    IG_CHECK_EQ_U(tx_id(&regs1, &ram1), 0x100u);
    IG_CHECK_EQ_U(tx_id(&regs2, &ram2), 0xFFFFu);
}

#ifndef IG_TEST_FDCAN_GATEWAY_NO_MAIN /* tests/unit/test_fdcan_classic.c reuses the cases */
int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_drive_frames_up_and_to_the_app);
    IG_RUN(test_controller_frames);
    return ig_test_finish();
}
#endif
