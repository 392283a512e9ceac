/* The FDCAN driver as the CiA 402 gateway image builds it
 * (-DIG_FDCAN_CLASSIC_ONLY, firmware/targets/stm32g4/module.mk): rings of
 * classic frames (8 data bytes, 24 bytes an element instead of 80). This
 * file compiles hal/stm32g4/ig_fdcan.c itself with that setting (the host
 * library's ig_fdcan.o, the FD build, is then not linked) and runs
 * tests/unit/test_fdcan_gateway.c's cases on it, plus what the setting
 * changes: an FD configuration refused, 8 data bytes kept each way with
 * the rest of the HAL frame zero, an FD element (impossible with FDOE off)
 * dropped and counted, a full ring the same length as the FD build's. */
#define IG_FDCAN_CLASSIC_ONLY 1
#define IG_TEST_FDCAN_GATEWAY_NO_MAIN 1
#include "hal/stm32g4/ig_fdcan.c"
#include "tests/unit/test_fdcan_gateway.c"

static void test_ring_element_is_classic(void)
{
    IG_CHECK_EQ_U((uint32_t)sizeof(ig_fdcan_ring_frame), 24u);
    IG_CHECK((uint32_t)sizeof(ig_fdcan_ring_frame) < (uint32_t)sizeof(ig_can_frame));
    IG_CHECK_EQ_U((uint32_t)(sizeof d1.rx_ring / sizeof d1.rx_ring[0]), IG_FDCAN_RING);
}

static void test_fd_configuration_refused(void)
{
    memset(&regs1, 0, sizeof regs1);
    regs1.CCCR = IG_FDCAN_CCCR_INIT;
    const ig_fdcan_config fd = {170000000u, 1000000u, 800u, 0u, 0u, true, true};
    IG_CHECK_EQ_INT(ig_fdcan_init(&d1, &regs1, &ram1, &fd), IG_E_ARG);
    const ig_fdcan_config brs = {170000000u, 1000000u, 800u, 5000000u, 750u, true, true};
    IG_CHECK_EQ_INT(ig_fdcan_init(&d1, &regs1, &ram1, &brs), IG_E_ARG);
    reset(&regs1, &ram1, &d1); /* classic: accepted */
    ig_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = 0x123u;
    f.len = 12u;
    f.flags = IG_CAN_FLAG_FD;
    IG_CHECK_EQ_INT(ig_fdcan_send(&d1, &f), IG_E_ARG);
}

static void test_eight_bytes_each_way(void)
{
    reset(&regs1, &ram1, &d1);
    /* received: id 0x181, 8 bytes 0x11..0x88 */
    ram1.rx_fifo0[0][0] = 0x181u << 18;
    ram1.rx_fifo0[0][1] = 8u << 16;
    ram1.rx_fifo0[0][2] = 0x44332211u;
    ram1.rx_fifo0[0][3] = 0x88776655u;
    regs1.RXF0S = 1u;
    ig_can_frame f;
    memset(&f, 0xA5, sizeof f);
    IG_CHECK_EQ_INT(ig_fdcan_receive(&d1, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x181u);
    IG_CHECK_EQ_U(f.len, 8u);
    IG_CHECK_EQ_U(f.flags, 0u);
    for (uint32_t i = 0u; i < IG_CAN_MAX_DATA; i++) {
        IG_CHECK_EQ_U(f.data[i], (i < 8u) ? (uint8_t)(0x11u * (i + 1u)) : 0u);
    }
    /* sent: the same 8 bytes reach TX buffer 0 */
    tx_clear(&regs1);
    f.id = 0x301u;
    IG_CHECK_EQ_INT(ig_fdcan_send(&d1, &f), IG_OK);
    IG_CHECK_EQ_U(tx_id(&regs1, &ram1), 0x301u);
    IG_CHECK_EQ_U(ram1.tx_buffer[0][2], 0x44332211u);
    IG_CHECK_EQ_U(ram1.tx_buffer[0][3], 0x88776655u);
    IG_CHECK_EQ_U((ram1.tx_buffer[0][1] >> 16) & 0xFu, 8u);
}

static void test_fd_element_dropped_and_counted(void)
{
    reset(&regs1, &ram1, &d1);
    ram1.rx_fifo0[0][0] = 0x181u << 18;
    ram1.rx_fifo0[0][1] = IG_FDCAN_E1_FDF | (15u << 16); /* FD, 64 bytes */
    regs1.RXF0S = 1u;
    ig_can_frame f;
    IG_CHECK_EQ_INT(ig_fdcan_receive(&d1, &f), IG_E_EMPTY);
    ig_hal_can_status st;
    IG_CHECK_EQ_INT(ig_fdcan_get_status(&d1, &st), IG_OK);
    IG_CHECK_EQ_U(st.rx_overflows, 1u);
}

static void test_ring_holds_its_length(void)
{
    reset(&regs1, &ram1, &d1);
    regs1.TXFQS = IG_FDCAN_TXFQS_TFQF; /* hardware FIFO full: every send stays in the ring */
    ig_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = 0x201u;
    f.len = 2u;
    for (uint32_t i = 0u; i < IG_FDCAN_RING; i++) {
        f.data[0] = (uint8_t)i;
        IG_CHECK_EQ_INT(ig_fdcan_send(&d1, &f), IG_OK);
    }
    IG_CHECK_EQ_INT(ig_fdcan_send(&d1, &f), IG_E_FULL);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_ring_element_is_classic);
    IG_RUN(test_fd_configuration_refused);
    IG_RUN(test_eight_bytes_each_way);
    IG_RUN(test_fd_element_dropped_and_counted);
    IG_RUN(test_ring_holds_its_length);
    IG_RUN(test_drive_frames_up_and_to_the_app);
    IG_RUN(test_controller_frames);
    return ig_test_finish();
}
